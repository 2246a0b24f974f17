/**
 * \file text_table.h
 * \brief Private helpers for the text formats (CSV, TUM, KITTI, OXTS): line reading,
 *        field splitting and locale-independent number parsing with clear errors.
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief One content line of a text file (1-based line number kept for errors). */
struct TextLine
{
  std::size_t number = 0;
  std::string text;
};

/** \brief Reads `path`; skips blank lines and lines whose first non-blank character is
 * '#'. Throws std::runtime_error naming `path` when it cannot be opened or read. */
std::vector<TextLine> readTextLines(const std::string& path);

/** \brief Splits `text` at `delim`; delim ' ' splits at any run of blanks/tabs.
 * Fields are trimmed. */
std::vector<std::string> splitFields(const std::string& text, char delim);

/** \brief Like splitFields but throws "<where>: expected N fields, found M". */
std::vector<std::string> splitExactly(const std::string& text,
                                      char delim,
                                      std::size_t n,
                                      const std::string& where);

/** \brief Parses a finite double; throws "<where>: <what> 'tok' is not a finite
 * number". */
double parseDouble(const std::string& token,
                   const std::string& where,
                   const std::string& what);

/** \brief Parses a base-10 integer; throws like parseDouble. */
long long
parseInt(const std::string& token, const std::string& where, const std::string& what);

/** \brief Shortest text that reads back to exactly `v` (std::to_chars). */
std::string formatDouble(double v);

/** \brief "path:line" for messages. */
std::string at(const std::string& path, std::size_t line);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
