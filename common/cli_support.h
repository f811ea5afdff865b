#pragma once
// Shared by the two command lines (scheduler/main.cpp, worker/main.cpp):
//   - a parse error becomes one line on stderr and exit code 2, with a
//     suggestion for a misspelt subcommand or option ("did you mean --rate?");
//   - the Markdown reference of every subcommand and option, written from the
//     same CLI11 definitions the binary parses with: `PROGRAM --help-markdown`
//     prints it, and docs/cli.md is that output (tests/unit/cli_docs.sh
//     checks that the committed file is up to date).

#include <string>

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace rheo {

// Prints the one-line reason for `e` (which `app` threw parsing argv) and
// returns the exit code: 0 for --help (CLI11 prints the help), else 2.
int report_parse_error(CLI::App& app, const CLI::ParseError& e, const std::string& program, int argc,
                       char** argv);

std::string cli_markdown(const CLI::App& app, const std::string& program);

}  // namespace rheo
