#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/csv_table.h>

#include <algorithm>
#include <iomanip>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

CsvTable::CsvTable(const std::vector<std::string>& columns, int digits)
: columns_(columns.size())
, digits_(digits)
{
  for (std::size_t i = 0; i < columns.size(); ++i)
    out_ << (i ? "," : "") << columns[i];
  out_ << "\n";
}

CsvTable&
CsvTable::row()
{
  if (rows_ > 0) {
    checkRow();
    out_ << "\n";
  }
  ++rows_;
  fields_ = 0;
  return *this;
}

void
CsvTable::beginField()
{
  if (rows_ == 0)
    throw std::logic_error("[pcl_penalty_icp::CsvTable] a field before row()");
  if (fields_++ > 0)
    out_ << ",";
}

void
CsvTable::checkRow() const
{
  if (fields_ != columns_)
    throw std::logic_error("[pcl_penalty_icp::CsvTable] row " + std::to_string(rows_)
                           + " has " + std::to_string(fields_) + " fields, the header "
                           + std::to_string(columns_));
}

CsvTable&
CsvTable::operator<<(const std::string& text)
{
  beginField();
  std::string field = text;
  std::replace(field.begin(), field.end(), ',', ';');
  out_ << field;
  return *this;
}

CsvTable&
CsvTable::operator<<(const char* text)
{
  return *this << std::string(text);
}

CsvTable&
CsvTable::operator<<(double value)
{
  return *this << Number{value, digits_};
}

CsvTable&
CsvTable::operator<<(Number number)
{
  beginField();
  out_ << std::setprecision(number.digits) << number.value;
  return *this;
}

CsvTable&
CsvTable::operator<<(bool value)
{
  beginField();
  out_ << (value ? 1 : 0);
  return *this;
}

std::string
CsvTable::str() const
{
  if (rows_ == 0)
    return out_.str();
  checkRow();
  return out_.str() + "\n";
}

void
CsvTable::save(const std::string& path) const
{
  writeTextAtomically(path, str());
}

} // namespace io
} // namespace pcl_penalty_icp
