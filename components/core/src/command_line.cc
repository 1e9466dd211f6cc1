#include "hx/core/command_line.h"

#include <CLI/CLI.hpp>

#include <utility>

namespace hx {

CommandLine::Option* CommandLine::Option::capture_default_str() {
  option_->capture_default_str();
  return this;
}

CommandLine::Option* CommandLine::Option::delimiter(char separator) {
  option_->delimiter(separator);
  return this;
}

CommandLine::Option* CommandLine::Option::range(int min, int max) {
  option_->check(CLI::Range(min, max));
  return this;
}

CommandLine::Option* CommandLine::Option::range(std::size_t min, std::size_t max) {
  option_->check(CLI::Range(min, max));
  return this;
}

CommandLine::Option* CommandLine::Option::range(double min, double max) {
  option_->check(CLI::Range(min, max));
  return this;
}

CommandLine::Option* CommandLine::Option::is_member(std::initializer_list<const char*> values) {
  option_->check(CLI::IsMember(values));
  return this;
}

CommandLine::Option* CommandLine::Option::non_negative() {
  option_->check(CLI::NonNegativeNumber);
  return this;
}

CommandLine::Option* CommandLine::Option::existing_file() {
  option_->check(CLI::ExistingFile);
  return this;
}

CommandLine::Option* CommandLine::Option::check(std::function<std::string(const std::string&)> validator,
                                                const std::string& description) {
  option_->check(std::move(validator), description);
  return this;
}

CommandLine::CommandLine(const std::string& description)
    : owned_(std::make_unique<CLI::App>(description)), app_(owned_.get()) {}

CommandLine::CommandLine(CLI::App& app) : app_(&app) {}

CommandLine::~CommandLine() = default;

CommandLine::Option* CommandLine::keep(CLI::Option* option) { return &options_.emplace_back(option); }

CommandLine::Option* CommandLine::add_option(const std::string& name, std::string& value, const std::string& help) {
  return keep(app_->add_option(name, value, help));
}

CommandLine::Option* CommandLine::add_option(const std::string& name, std::vector<std::string>& values,
                                             const std::string& help) {
  return keep(app_->add_option(name, values, help));
}

CommandLine::Option* CommandLine::add_option(const std::string& name, double& value, const std::string& help) {
  return keep(app_->add_option(name, value, help));
}

CommandLine::Option* CommandLine::add_option(const std::string& name, int& value, const std::string& help) {
  return keep(app_->add_option(name, value, help));
}

CommandLine::Option* CommandLine::add_option(const std::string& name, std::uint16_t& value, const std::string& help) {
  return keep(app_->add_option(name, value, help));
}

CommandLine::Option* CommandLine::add_option(const std::string& name, std::size_t& value, const std::string& help) {
  return keep(app_->add_option(name, value, help));
}

CommandLine::Option* CommandLine::add_flag(const std::string& name, bool& value, const std::string& help) {
  return keep(app_->add_flag(name, value, help));
}

std::optional<int> CommandLine::parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app_->exit(e);
  }
  return std::nullopt;
}

std::size_t CommandLine::count(const std::string& name) const { return app_->count(name); }

}  // namespace hx
