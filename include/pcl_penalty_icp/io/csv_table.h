/**
 * \file csv_table.h
 * \brief A CSV table written row by row: the mapper's scans.csv and the benchmarks'
 *        tables share its header handling, number formatting and column checks.
 *
 * \code
 * pcl_penalty_icp::io::CsvTable table({"index", "stamp", "residual_m"});
 * table.row() << 3 << CsvTable::digits(stamp, 15) << residual;
 * table.save("scans.csv");                              // atomically
 * \endcode
 */
#pragma once

#include <pcl/memory.h>

#include <cstddef>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Comma-separated table with a header line. Numbers are written like
 * `std::ostream` writes them at `setprecision(digits)` (general format), integers in
 * full, bools as 1/0. A field holds no delimiter: a ',' in a text field becomes ';'.
 * Every row must have as many fields as there are columns (std::logic_error). */
class CsvTable
{
public:
  using Ptr = pcl::shared_ptr<CsvTable>;
  using ConstPtr = pcl::shared_ptr<const CsvTable>;

  /** \brief A number with its own significant digits (e.g. stamps at 15). */
  struct Number
  {
    double value;
    int digits;
  };
  static Number
  digits(double value, int digits)
  {
    return {value, digits};
  }

  /** \brief A table with these columns; numbers get `digits` significant digits. */
  explicit CsvTable(const std::vector<std::string>& columns, int digits = 6);

  /** \brief Ends the current row (if any) and starts a new one. */
  CsvTable& row();

  CsvTable& operator<<(const std::string& text);
  CsvTable& operator<<(const char* text);
  CsvTable& operator<<(double value);
  CsvTable& operator<<(Number number);
  CsvTable& operator<<(bool value);
  template <typename Int, typename = std::enable_if_t<std::is_integral<Int>::value>>
  CsvTable&
  operator<<(Int value)
  {
    beginField();
    out_ << value;
    return *this;
  }

  /** \brief Rows written so far (the header not counted). */
  std::size_t
  rows() const
  {
    return rows_;
  }
  /** \brief The whole table: header and rows, each ended by '\n'. */
  std::string str() const;
  /** \brief Writes str() to `path` atomically (see writeTextAtomically). */
  void save(const std::string& path) const;

private:
  void beginField();
  void checkRow() const;

  std::ostringstream out_;
  std::size_t columns_ = 0;
  std::size_t fields_ = 0; ///< fields in the current row
  std::size_t rows_ = 0;
  int digits_ = 6;
};

} // namespace io
} // namespace pcl_penalty_icp
