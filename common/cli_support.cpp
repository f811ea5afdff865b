#include "common/cli_support.h"

#include <iostream>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/suggest.h"

namespace rheo {

namespace {

std::vector<const CLI::App*> subcommands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

std::vector<std::string> long_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* o : app.get_options())
    if (!o->get_group().empty())  // hidden (deprecated) names are not suggested
      for (const auto& n : o->get_lnames()) out.push_back("--" + n);
  return out;
}

}  // namespace

int report_parse_error(CLI::App& app, const CLI::ParseError& e, const std::string& program, int argc,
                       char** argv) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help
  std::vector<std::string> names;
  for (const CLI::App* s : subcommands(app)) names.push_back(s->get_name());
  const CLI::App* cmd = nullptr;
  std::string where = program;
  for (int i = 1; i < argc; ++i) {
    const std::string t = argv[i];
    if (!t.empty() && t[0] == '-') continue;
    for (const CLI::App* s : subcommands(app))
      if (s->get_name() == t) cmd = s;
    if (!cmd && i == 1 && !names.empty()) {
      const std::string near = closest_match(t, names);
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::cerr << program << ": unknown command '" << t << "'"
                << (near.empty() ? "" : "; did you mean " + near + "?") << " (commands: " << list << ")\n";
      return 2;
    }
    if (cmd) {
      where += " " + cmd->get_name();
      break;
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string t = argv[i];
    if (t.rfind("--", 0) != 0 || t.size() == 2) continue;
    const std::string name = t.substr(0, t.find('='));
    if ((cmd && cmd->get_option_no_throw(name)) || app.get_option_no_throw(name)) continue;
    std::vector<std::string> known = cmd ? long_names(*cmd) : std::vector<std::string>{};
    for (const auto& n : long_names(app)) known.push_back(n);
    const std::string near = closest_match(name, known);
    std::cerr << where << ": unknown option " << name << (near.empty() ? "" : "; did you mean " + near + "?")
              << " (see " << where << " --help)\n";
    return 2;
  }
  std::cerr << where << ": " << e.what() << " (see " << where << " --help)\n";
  return 2;
}

namespace {

std::string cell(std::string s) {
  for (auto& c : s)
    if (c == '|') c = '/';
  return s;
}

void options_table(std::ostream& out, const CLI::App& app) {
  std::vector<const CLI::Option*> shown;
  for (const CLI::Option* o : app.get_options())
    if (!o->get_group().empty() && o->get_name() != "--help" && o->get_name() != "--help-all") shown.push_back(o);
  if (shown.empty()) return;
  out << "| option | value | default | meaning |\n| --- | --- | --- | --- |\n";
  for (const CLI::Option* o : shown) {
    std::string name = o->get_positional() ? o->get_name(true) : "";
    if (!o->get_positional())
      for (const auto& n : o->get_lnames()) name += (name.empty() ? "--" : ", --") + n;
    std::string value = o->get_type_name();
    if (o->get_expected_max() == 0) value = "(flag)";
    std::string def = o->get_default_str();
    if (o->get_required()) def = "required";
    out << "| `" << name << "` | " << cell(value) << " | " << cell(def.empty() ? "" : "`" + def + "`") << " | "
        << cell(o->get_description()) << " |\n";
  }
}

}  // namespace

std::string cli_markdown(const CLI::App& app, const std::string& program) {
  std::ostringstream out;
  out << "## `" << program << "`\n\n" << app.get_description() << "\n\n";
  options_table(out, app);
  for (const CLI::App* s : subcommands(app)) {
    out << "\n### `" << program << " " << s->get_name() << "`\n\n" << s->get_description() << "\n\n";
    options_table(out, *s);
  }
  return out.str();
}

}  // namespace rheo
