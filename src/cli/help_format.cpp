// `--help` text wrapped to a terminal's width: CLI11 prints each description on one line, however
// long (a command's reached 342 columns).
#include <CLI/CLI.hpp>

#include <cstddef>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"

namespace wayguide::cli {

std::string wrap_words(const std::string& text, std::size_t width) {
  std::string out;
  std::istringstream paragraphs(text);
  std::string paragraph;
  bool first_paragraph = true;
  while (std::getline(paragraphs, paragraph)) {
    if (!first_paragraph) out += '\n';
    first_paragraph = false;
    std::istringstream words(paragraph);
    std::string word;
    std::size_t column = 0;
    while (words >> word) {
      if (column > 0 && column + 1 + word.size() > width) {
        out += '\n';
        column = 0;
      } else if (column > 0) {
        out += ' ';
        ++column;
      }
      out += word;  // a word longer than the width stands alone on its line
      column += word.size();
    }
  }
  return out;
}

namespace {

class WrappingFormatter : public CLI::Formatter {
 public:
  explicit WrappingFormatter(std::size_t width) : width_(width) { column_width(30); }

  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrap_words(CLI::Formatter::make_option_desc(opt), description_width());
  }
  // An option's type and choices ("TEXT:{agsmc,asmc,...}") broken after commas, continued four
  // columns in.
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::string opts = CLI::Formatter::make_option_opts(opt);
    const std::size_t name = make_option_name(opt, false).size() + 2;
    if (name + opts.size() <= width_) return opts;
    std::string out;
    std::size_t column = name;
    std::size_t begin = 0;
    while (begin < opts.size()) {
      std::size_t end = opts.find(',', begin);
      end = end == std::string::npos ? opts.size() : end + 1;
      const std::size_t piece = end - begin;
      if (column + piece > width_ && !out.empty()) {
        out += "\n    ";
        column = 4;
      }
      out.append(opts, begin, piece);
      column += piece;
      begin = end;
    }
    return out;
  }
  std::string make_subcommand(const CLI::App* sub) const override {
    std::stringstream out;
    CLI::detail::format_help(out, sub->get_display_name(true),
                             wrap_words(sub->get_description(), description_width()),
                             get_column_width());
    return out.str();
  }
  std::string make_description(const CLI::App* app) const override {
    const std::string description = CLI::Formatter::make_description(app);
    return description.empty() ? description : wrap_words(description, width_) + "\n";
  }

 private:
  std::size_t description_width() const {
    return width_ > get_column_width() + 20 ? width_ - get_column_width() : 20;
  }
  std::size_t width_;
};

}  // namespace

std::shared_ptr<CLI::Formatter> wrapping_help_formatter(std::size_t width) {
  return std::make_shared<WrappingFormatter>(width);
}

}  // namespace wayguide::cli
