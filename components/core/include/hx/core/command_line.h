// A program's command line: CLI11 behind a small facade compiled once, in
// hx_core. Why: CLI11 2.1 is header-only, and a translation unit that builds
// a CLI::App and adds options to it compiles much of the library: a node's
// main took 7-13 s of CPU more with it, nearly as much as the rest of the
// main. With the facade a node's main includes no CLI11 header at all
// (docs/performance.md, "The build").
//
// The names are CLI11's, and each call is the same CLI11 call made in
// command_line.cc, so that options, --help and exit codes are CLI11's:
//
//   hx::CommandLine app{"hx_x: what it does"};
//   app.add_option("--rate", o.rate_hz, "Loop rate in Hz")->capture_default_str()->range(0.1, 20000.0);
//   app.add_flag("--verbose", o.verbose, "More output");
//   if (const std::optional<int> exit_code = app.parse(argc, argv)) return *exit_code;   // CLI11_PARSE
//
// A program with subcommands (the hx command) uses CLI::App directly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace hx {

class CommandLine {
 public:
  /// One option: CLI::Option's refinements under their CLI11 names; the
  /// validators CLI::Range, CLI::IsMember, CLI::NonNegativeNumber and
  /// CLI::ExistingFile as range(), is_member(), non_negative(), existing_file().
  class Option {
   public:
    explicit Option(CLI::Option* option) : option_(option) {}
    Option* capture_default_str();
    Option* delimiter(char separator);
    /// CLI::Range(min, max): the type of the bounds is the one --help names (INT, UINT, FLOAT).
    Option* range(int min, int max);
    Option* range(std::size_t min, std::size_t max);
    Option* range(double min, double max);
    Option* is_member(std::initializer_list<const char*> values);
    Option* non_negative();
    Option* existing_file();
    /// check(validator, description): `validator` returns the error, empty when the value is good.
    Option* check(std::function<std::string(const std::string&)> validator, const std::string& description);

   private:
    CLI::Option* option_;
  };

  /// A program's own command line; `description` heads --help.
  explicit CommandLine(const std::string& description);
  /// The options of an App made elsewhere (a subcommand).
  explicit CommandLine(CLI::App& app);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  Option* add_option(const std::string& name, std::string& value, const std::string& help);
  Option* add_option(const std::string& name, std::vector<std::string>& values, const std::string& help);
  Option* add_option(const std::string& name, double& value, const std::string& help);
  Option* add_option(const std::string& name, int& value, const std::string& help);
  Option* add_option(const std::string& name, std::uint16_t& value, const std::string& help);
  Option* add_option(const std::string& name, std::size_t& value, const std::string& help);
  Option* add_flag(const std::string& name, bool& value, const std::string& help);

  /// CLI11_PARSE: nothing when the program goes on; else the exit code, after
  /// --help's text or the error (CLI::App::exit).
  std::optional<int> parse(int argc, char** argv);
  /// How many times `name` was given.
  std::size_t count(const std::string& name) const;

  CLI::App& app() { return *app_; }
  const CLI::App& app() const { return *app_; }

 private:
  Option* keep(CLI::Option* option);

  std::unique_ptr<CLI::App> owned_;  // empty when the App is another's
  CLI::App* app_;
  std::deque<Option> options_;  // stable addresses: add_option returns pointers into it
};

}  // namespace hx
