#include "help_format.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>

#include "fingering/core/error.hpp"

namespace fingering::app {
namespace {

bool is_number(const std::string& s) {
  if (s.empty()) return false;
  double v = 0;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e;
}

std::vector<std::string> split_top(const std::string& s, char sep) {
  // Splits at `sep` outside braces/brackets (a validator's description may hold commas).
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (const char c : s) {
    if (c == '{' || c == '[' || c == '(') ++depth;
    if (c == '}' || c == ']' || c == ')') --depth;
    if (c == sep && depth == 0) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// "{a,b}" from IsMember or "value in {a->0,b->1}" from CheckedTransformer -> {a,b}; "" if neither.
std::string choice_words(const std::string& desc) {
  // CheckedTransformer adds " OR {0,1}" (the enum's numbers, also accepted): words only.
  const auto open = desc.find('{');
  const auto close = desc.find('}', open == std::string::npos ? 0 : open);
  if (open == std::string::npos || close == std::string::npos || close < open) return {};
  if (open != 0 && desc.rfind("value in ", 0) != 0) return {};
  std::string words;
  for (std::string item : split_top(desc.substr(open + 1, close - open - 1), ',')) {
    if (const auto arrow = item.find("->"); arrow != std::string::npos) item.resize(arrow);
    words += (words.empty() ? "" : ",") + item;
  }
  return "{" + words + "}";
}

class HelpFormatter final : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    std::ostringstream out;
    if (opt->get_type_size() != 0) {
      const std::string label = option_label(*opt);
      if (!label.empty()) out << " " << label;
      if (!opt->get_default_str().empty()) out << " (default " << opt->get_default_str() << ")";
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) {
        out << " ...";
      } else if (opt->get_expected_min() > 1) {
        out << " x " << opt->get_expected();
      }
      if (opt->get_required()) out << " " << get_label("REQUIRED");
    }
    if (!opt->get_excludes().empty()) {
      out << " " << get_label("Excludes") << ":";
      for (const CLI::Option* op : opt->get_excludes()) out << " " << op->get_name();
    }
    return out.str();
  }
};

// Every long and short flag of `app` and of the apps above it (--help, --version live there).
std::vector<std::string> flag_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* a = &app; a != nullptr; a = a->get_parent()) {
    for (const CLI::Option* o : a->get_options()) {
      for (const auto& l : o->get_lnames()) names.push_back("--" + l);
      for (const auto& s : o->get_snames()) names.push_back("-" + s);
    }
  }
  return names;
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(s->get_name());
  }
  return names;
}

const CLI::App* find_subcommand(const CLI::App& app, const std::string& name) {
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (s->check_name(name)) return s;
  }
  return nullptr;
}

bool has_flag(const CLI::App& app, const std::string& name) {
  for (const CLI::App* a = &app; a != nullptr; a = a->get_parent()) {
    if (a->get_option_no_throw(name) != nullptr) return true;
  }
  return false;
}

}  // namespace

std::shared_ptr<CLI::Formatter> make_help_formatter() {
  auto f = std::make_shared<HelpFormatter>();
  f->column_width(34);
  return f;
}

std::string option_label(const CLI::Option& opt) {
  const std::vector<std::string> parts = split_top(opt.get_type_name(), ':');
  std::string base = parts.empty() ? "" : parts[0];
  std::string label;
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const std::string& d = parts[k];
    if (const std::string words = choice_words(d); !words.empty()) {
      label = words;
    } else if (d == "FILE" || d == "DIR" || d == "PATH(existing)" || d == "PATH(non-existing)") {
      if (label.empty()) label = d == "FILE" ? "FILE" : d == "DIR" ? "DIR" : "PATH";
    }
  }
  if (!label.empty()) return label;
  if (base == "FLOAT") return "NUMBER";
  if (base == "UINT") return "INT";
  // Flags bound to text but holding a number (parsed later with their own checks).
  if (base == "TEXT" && is_number(opt.get_default_str())) return "NUMBER";
  return base;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const auto bare = [](const std::string& s) {
    std::size_t k = 0;
    while (k < s.size() && s[k] == '-') ++k;
    return s.substr(k);
  };
  const std::string w = bare(word);
  if (w.empty()) return {};
  // A typo: at most a third of the letters wrong (one for short words, three at most).
  const std::size_t limit = std::clamp<std::size_t>(w.size() / 3, 1, 3);
  std::string best;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const std::string b = bare(c);
    std::size_t d = edit_distance(w, b);
    // A unique prefix of a long name ("--thresh" for "--threshold") counts as close too.
    if (w.size() >= 3 && b.rfind(w, 0) == 0) d = std::min<std::size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string unknown_argument(const CLI::App& app, const std::vector<std::string>& args) {
  const CLI::App* current = &app;
  bool any_subcommand = false;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& t = args[k];
    if (t == "--") break;
    if (t.size() > 1 && t[0] == '-' && !is_number(t)) {
      const std::string name = t.substr(0, t.find('='));
      if (has_flag(*current, name)) continue;
      const std::string near = closest(name, flag_names(*current));
      const std::string where = current == &app ? "" : current->get_name() + ": ";
      return where + "unknown flag '" + name + "'" +
             (near.empty() ? "" : " (did you mean '" + near + "'?)");
    }
    if (const CLI::App* sub = find_subcommand(*current, t)) {
      current = sub;
      any_subcommand = true;
      continue;
    }
    // A word where the top level expects its subcommand.
    if (!any_subcommand) {
      const std::string near = closest(t, subcommand_names(*current));
      return "unknown subcommand '" + t + "'" +
             (near.empty() ? "" : " (did you mean '" + near + "'?)");
    }
  }
  return {};
}

void register_help(CLI::App& app, Runner& run) {
  auto topic = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand("help", "show the help of fingering or of a subcommand");
  cmd->add_option("subcommand", *topic, "e.g. dumps, or simulate fluidisation");
  cmd->callback([&app, &run, topic] {
    const CLI::App* target = &app;
    std::string prefix;
    for (const auto& name : *topic) {
      const CLI::App* sub = find_subcommand(*target, name);
      if (sub == nullptr || sub->get_name() == "help") {
        std::vector<std::string> names = subcommand_names(*target);
        names.erase(std::remove(names.begin(), names.end(), "help"), names.end());
        const std::string near = closest(name, names);
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw InputError("help " + name + ": no such subcommand" +
                         (target == &app ? "" : " of " + target->get_name()) +
                         (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; expected " +
                         (list.empty() ? "none (it has no subcommands)" : list));
      }
      prefix += (prefix.empty() ? "" : " ") + target->get_name();
      target = sub;
    }
    // Through the formatter: App::help() of the top level would show the help of its selected
    // subcommand, which is `help` itself.
    const std::string text = target->get_formatter()->make_help(
        target,
        prefix.empty() ? target->get_name() : prefix + " " + target->get_name(),
        CLI::AppFormatMode::Normal);
    run = [text] {
      std::fputs(text.c_str(), stdout);
      return 0;
    };
  });
}

}  // namespace fingering::app
