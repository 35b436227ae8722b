#include "fingering/particles/snapshot_source.hpp"

#include <map>
#include <set>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/dump_local.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"

namespace fingering::particles {

void check_frame(Frame& frame, bool snapshot_checked) {
  if (!snapshot_checked) validate_snapshot(frame.snapshot);
  frame.matches.clear();
  for (const auto& c : frame.contacts) {
    validate_contacts(c);
    frame.matches.push_back(match_contacts(c, frame.snapshot, true));
  }
}

namespace {

using ContactsByStep = std::map<std::int64_t, Contacts>;

ContactsByStep read_contacts(const std::vector<std::filesystem::path>& files,
                             const std::string& layout,
                             ContactKind kind,
                             const UnitScale& units) {
  ContactsByStep by_step;
  DumpLocalOptions o;
  o.units = units;
  o.layout = ContactLayout::from_keywords(layout, kind);
  for (const auto& f : files) {
    DumpLocalReader reader(f, o);
    Contacts c;
    while (reader.next(c)) {
      if (by_step.count(c.step)) {
        throw InputError(c.source + ": a second contact block for step " + std::to_string(c.step));
      }
      by_step.emplace(c.step, std::move(c));
      c = Contacts{};
    }
  }
  return by_step;
}

class FileSource final : public SnapshotSource {
 public:
  FileSource(std::vector<std::filesystem::path> paths, SnapshotSourceOptions o)
      : paths_(std::move(paths)), options_(std::move(o)) {
    pairs_ = read_contacts(
        options_.contact_files, options_.contact_layout, ContactKind::kPair, options_.units);
    walls_ = read_contacts(options_.wall_contact_files,
                           options_.wall_contact_layout,
                           ContactKind::kWall,
                           options_.units);
  }

  bool next(Frame& frame) override {
    while (true) {
      if (!open_) {
        if (file_ == paths_.size()) return false;
        open_file(paths_[file_]);
      }
      frame.contacts.clear();
      frame.gas = GasFields{};
      const bool got = hdf5_ ? next_hdf5(frame) : next_text(frame);
      if (got) {
        check_frame(frame, /*snapshot_checked=*/true);  // the readers validated the snapshot
        return true;
      }
      hdf5_.reset();
      text_.reset();
      open_ = false;
      ++file_;
    }
  }

  std::vector<std::string> inputs() const override {
    std::vector<std::string> v;
    for (const auto& p : paths_) v.push_back(p.string());
    for (const auto& p : options_.contact_files) v.push_back(p.string());
    for (const auto& p : options_.wall_contact_files) v.push_back(p.string());
    return v;
  }

  std::vector<std::int64_t> unmatched_contact_steps() const override {
    std::set<std::int64_t> steps;
    for (const auto* by_step : {&pairs_, &walls_}) {
      for (const auto& [step, _] : *by_step) {
        if (!seen_steps_.count(step)) steps.insert(step);
      }
    }
    return {steps.begin(), steps.end()};
  }

 private:
  void open_file(const std::filesystem::path& path) {
    // By its type before a byte is read: detecting the format of a FIFO blocked `render` and
    // `dumps` for ever (issue 23's re-measure).
    require_regular_file(path, "a particle snapshot file (LIGGGHTS dump or HDF5)");
    const ParticleFormat fmt = options_.format ? *options_.format : detect_format(path);
    if (fmt == ParticleFormat::kDumpLocal) {
      throw InputError(path.string() + ": a dump local (contacts) file; pass it as " +
                       options_.names.contacts + " or " + options_.names.wall_contacts);
    }
    if (fmt == ParticleFormat::kHdf5) {
      if (!pairs_.empty() || !walls_.empty()) {
        throw InputError(path.string() +
                         ": an HDF5 snapshot file carries its own contacts; contact dump files "
                         "go with text dumps only");
      }
      if (!options_.units.is_identity()) {
        throw InputError(path.string() + ": an HDF5 snapshot file is in SI; " +
                         options_.names.units + " applies to text dumps only");
      }
      hdf5_ = std::make_unique<Hdf5SnapshotReader>(path);
    } else {
      DumpCustomOptions o;
      o.timestep_s = options_.timestep_s;
      o.units = options_.units;
      text_ = std::make_unique<DumpCustomReader>(path, o);
    }
    open_ = true;
  }

  bool next_hdf5(Frame& frame) {
    Contacts c;
    if (!hdf5_->next(frame.snapshot, &c, &frame.gas)) return false;
    if (c.size()) frame.contacts.push_back(std::move(c));
    return true;
  }

  bool next_text(Frame& frame) {
    if (!text_->next(frame.snapshot)) return false;
    const std::int64_t step = frame.snapshot.step;
    seen_steps_.insert(step);
    // Copies: the same step may be analysed again from another file (it is then rejected as a
    // repeated time by the analysis, with both sources named).
    if (const auto p = pairs_.find(step); p != pairs_.end()) frame.contacts.push_back(p->second);
    if (const auto w = walls_.find(step); w != walls_.end()) frame.contacts.push_back(w->second);
    return true;
  }

  std::vector<std::filesystem::path> paths_;
  SnapshotSourceOptions options_;
  ContactsByStep pairs_, walls_;
  std::set<std::int64_t> seen_steps_;
  std::size_t file_ = 0;
  bool open_ = false;
  std::unique_ptr<Hdf5SnapshotReader> hdf5_;
  std::unique_ptr<DumpCustomReader> text_;
};

}  // namespace

std::unique_ptr<SnapshotSource> open_snapshots(const std::vector<std::filesystem::path>& paths,
                                               const SnapshotSourceOptions& options) {
  return std::make_unique<FileSource>(paths, options);
}

}  // namespace fingering::particles
