#pragma once
// A block of a document that the code generates (a table of the registry's laws, of a struct's
// fields): the text between an opening marker line and a closing marker must be what the code
// makes now. With WAYGUIDE_UPDATE_DOCS set, the block is rewritten instead (review the diff).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "test_files.hpp"
#include "wayguide/config/field_reader.hpp"

namespace wayguide::testing {

/// Checks (or, with WAYGUIDE_UPDATE_DOCS, rewrites) the block of `doc` between the line `open`
/// (with its newline) and the next `close`.
inline void expect_generated_block(const std::filesystem::path& doc, const std::string& open,
                                   const std::string& close, const std::string& expected) {
  std::string text = read_file(doc);
  ASSERT_FALSE(text.empty()) << doc;
  const std::size_t begin = text.find(open);
  ASSERT_NE(begin, std::string::npos) << doc << " has no block " << open;
  const std::size_t body = begin + open.size();
  const std::size_t end = text.find(close, body);
  ASSERT_NE(end, std::string::npos)
      << doc << ": the block " << open << " is not closed by " << close;
  if (std::getenv("WAYGUIDE_UPDATE_DOCS") != nullptr) {
    text.replace(body, end - body, expected);
    std::ofstream(doc, std::ios::binary) << text;
    return;
  }
  EXPECT_EQ(text.substr(body, end - body), expected)
      << doc << ": the block " << open
      << "is not what the code makes; run the test with WAYGUIDE_UPDATE_DOCS=1 to rewrite it";
}

/// Every table of `tables` (pairs of a name and its config::FieldRow list) is the block
/// `<!-- fields: NAME -->` … `<!-- end fields -->` of `doc`, and `doc` has no such block that
/// `tables` does not name.
template <class Tables>
void expect_field_tables(const std::filesystem::path& doc, const Tables& tables) {
  std::set<std::string> known;
  for (const auto& [name, rows] : tables) {
    expect_generated_block(doc, "<!-- fields: " + name + " -->\n", "<!-- end fields -->",
                           config::field_table_markdown(rows));
    known.insert(name);
  }
  const std::string text = read_file(doc);
  for (std::size_t at = text.find("<!-- fields: "); at != std::string::npos;
       at = text.find("<!-- fields: ", at + 1)) {
    const std::size_t close = text.find(" -->", at);
    EXPECT_EQ(known.count(text.substr(at + 13, close - at - 13)), 1u)
        << doc << ": a block the code does not make: " << text.substr(at, 40);
  }
}

}  // namespace wayguide::testing
