// Progress: what bar and lines modes print, driven by a clock the test sets (no sleeps, no
// dependence on the machine's speed).
#include "fingering/core/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "fingering/core/error.hpp"

namespace fingering {
namespace {

// A temporary file and what was written to it.
struct Capture {
  std::FILE* f = std::tmpfile();
  ~Capture() { std::fclose(f); }
  std::string text() const {
    std::fflush(f);
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
    return s;
  }
};

TEST(Progress, StatusTextWithAndWithoutATotal) {
  EXPECT_EQ(Progress::status_text(120, 500, 10.0), "120/500 (24 %), 12.0/s, ETA 31.7 s");
  // Unknown total (issue 22: "22/0 ... ETA 0.0 s"): the count and the rate only.
  EXPECT_EQ(Progress::status_text(22, 0, 4.0), "22, 5.50/s");
  EXPECT_EQ(Progress::status_text(500, 500, 125.0), "500/500 (100 %), 4.00/s, done in 2 min 5 s");
  // Long runs in hours and minutes: 9000 left at 1/s.
  EXPECT_EQ(Progress::status_text(1000, 10000, 1000.0),
            "1000/10000 (10 %), 1.00/s, ETA 2 h 30 min");
  EXPECT_EQ(Progress::status_text(0, 10, 0.0), "0/10 (0 %), 0.00/s");
}

TEST(Progress, LinesAtTheIntervalWithTheEtaOfTheWholeRun) {
  Capture cap;
  double t = 0;
  {
    ProgressOptions o;
    o.out = cap.f;
    o.line_interval_s = 10;
    o.clock = [&t] { return t; };
    Progress p("simulate steps", 100, ProgressMode::kLines, o);
    for (int i = 0; i < 100; ++i) {
      t += 0.5;  // 2 steps per second
      p.advance();
    }
  }
  const std::string s = cap.text();
  // Lines at t = 10, 20, ... 50 s (every 20 steps); the end adds none (it was just said).
  EXPECT_EQ(s,
            "fingering: progress: simulate steps 20/100 (20 %), 2.00/s, ETA 40.0 s\n"
            "fingering: progress: simulate steps 40/100 (40 %), 2.00/s, ETA 30.0 s\n"
            "fingering: progress: simulate steps 60/100 (60 %), 2.00/s, ETA 20.0 s\n"
            "fingering: progress: simulate steps 80/100 (80 %), 2.00/s, ETA 10.0 s\n"
            "fingering: progress: simulate steps 100/100 (100 %), 2.00/s, done in 50.0 s\n");
}

TEST(Progress, ShortRunsStaySilentInLinesMode) {
  Capture cap;
  double t = 0;
  {
    ProgressOptions o;
    o.out = cap.f;
    o.clock = [&t] { return t; };
    Progress p("frames", 0, ProgressMode::kLines, o);
    for (int i = 0; i < 50; ++i) {
      t += 0.1;
      p.advance();
    }
  }
  EXPECT_EQ(cap.text(), "");
}

TEST(Progress, BarWithUnknownTotalHasNoFractionOrEta) {
  Capture cap;
  double t = 0;
  {
    ProgressOptions o;
    o.out = cap.f;
    o.clock = [&t] { return t; };
    Progress p("snapshots", 0, ProgressMode::kBar, o);
    t = 2;
    p.advance(4);
    p.set_label("snapshots (file 2)");
    t = 4;
    p.advance(4);
  }
  EXPECT_EQ(cap.text(),
            "\rsnapshots 4, 2.00/s   \rsnapshots (file 2) 8, 2.00/s   "
            "\rsnapshots (file 2) 8, 2.00/s   \n");
}

TEST(Progress, TotalKnownLaterAndNoneDrawsNothing) {
  Capture cap;
  double t = 0;
  {
    ProgressOptions o;
    o.out = cap.f;
    o.line_interval_s = 1;
    o.clock = [&t] { return t; };
    Progress p("snapshots", 0, ProgressMode::kLines, o);
    t = 1;
    p.advance();
    p.set_total(4);
    t = 2;
    p.advance();
    Progress none("x", 4, ProgressMode::kNone, o);
    none.advance(4);
  }
  EXPECT_EQ(cap.text(),
            "fingering: progress: snapshots 1, 1.00/s\n"
            "fingering: progress: snapshots 2/4 (50 %), 1.00/s, ETA 2.0 s\n");
}

TEST(Progress, ModesByName) {
  EXPECT_EQ(parse_progress_mode("lines", "--progress"), ProgressMode::kLines);
  EXPECT_EQ(parse_progress_mode("bar", "--progress"), ProgressMode::kBar);
  EXPECT_EQ(parse_progress_mode("none", "--progress"), ProgressMode::kNone);
  EXPECT_EQ(parse_progress_mode("auto", "--progress"), ProgressMode::kAuto);
  EXPECT_EQ(progress_mode_name(ProgressMode::kLines), "lines");
  try {
    (void)parse_progress_mode("fancy", "--progress");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--progress: expected auto, bar, lines or none, got 'fancy'");
  }
  EXPECT_EQ(Progress::resolve(ProgressMode::kBar, true), ProgressMode::kNone);
  EXPECT_EQ(Progress::resolve(ProgressMode::kLines, false), ProgressMode::kLines);
  EXPECT_EQ(Progress::resolve(ProgressMode::kBar, false), ProgressMode::kBar);
}

}  // namespace
}  // namespace fingering
