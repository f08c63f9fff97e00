#pragma once
// The pieces of VTK's XML formats (ParaView's .vtp, .vti, .pvd) that gdrag writes and reads
// back: data arrays in one appended raw binary block (native byte order, UInt64 byte-count
// headers, version 1.0), and a small reader for exactly those files. The reader knows no more
// XML than these files use; it is not a general VTK reader.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace gdrag::io {

// Escapes &, <, >, " and ' for an XML attribute value.
std::string xml_escape(const std::string& text);

// `<VTKFile type="TYPE" version="1.0" byte_order="..." header_type="UInt64">`
std::string vtk_file_element(const std::string& type);

// Collects arrays for the appended section. Each add() returns the self-closing DataArray
// element that points at the array; the values are referenced, not copied, and must outlive
// write().
class VtkAppendedData {
 public:
  std::string add(const std::string& name, std::span<const double> values, int components = 1,
                  const std::string& extra_attributes = "");
  std::string add(const std::string& name, std::span<const std::int64_t> values, int components = 1,
                  const std::string& extra_attributes = "");
  std::string add(const std::string& name, std::span<const std::int32_t> values, int components = 1,
                  const std::string& extra_attributes = "");
  // `<AppendedData encoding="raw">_` + every array (byte count, then bytes) + the closing tag.
  void write(std::ostream& out) const;

 private:
  std::string add_bytes(const std::string& name, const char* type, const void* data,
                        std::size_t bytes, int components, const std::string& extra_attributes);
  struct Block {
    const void* data;
    std::size_t bytes;
  };
  std::vector<Block> blocks_;
  std::uint64_t offset_ = 0;
};

// Reads a file written with VtkAppendedData: the DataArray elements (with the element they sit
// in) and their data. Every inconsistency is a UserError that names the file.
class VtkXmlReader {
 public:
  VtkXmlReader(const std::filesystem::path& file, const std::string& expected_type);

  struct ArrayInfo {
    std::string section;  // the enclosing element: PointData, Points, FieldData, ...
    std::map<std::string, std::string> attributes;
  };
  // The attribute of the first element called `element` (e.g. Piece/NumberOfPoints).
  std::string element_attribute(const std::string& element, const std::string& attribute) const;
  std::size_t element_count(const std::string& element, const std::string& attribute) const;
  // The array called `name` in `section` (Points' array may be unnamed: pass name ""), with
  // `components` values per tuple and `tuples` tuples.
  std::vector<double> float64_array(const std::string& section, const std::string& name,
                                    int components, std::size_t tuples) const;
  std::vector<std::int64_t> int64_array(const std::string& section, const std::string& name,
                                        int components, std::size_t tuples) const;
  std::vector<std::int32_t> int32_array(const std::string& section, const std::string& name,
                                        int components, std::size_t tuples) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  const ArrayInfo& find(const std::string& section, const std::string& name) const;
  // The start of the array's bytes once its type, size and place in the file check out.
  const char* block(const ArrayInfo& info, const char* type, int components, std::size_t tuples,
                    std::size_t value_size) const;
  template <class T>
  std::vector<T> typed_array(const std::string& section, const std::string& name, const char* type,
                             int components, std::size_t tuples) const;

  std::filesystem::path file_;
  std::string text_;
  std::size_t data_start_ = 0;  // first byte after the '_' of AppendedData
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> elements_;
  std::vector<ArrayInfo> arrays_;
};

}  // namespace gdrag::io
