/// @file .npy reader and writer.

#include "daemon/io/npy.h"

#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace uvd::io {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
  std::size_t data_offset = 0;
};

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw NpyError(path + ": " + reason);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Header parse_header(const std::string& path, const std::string& bytes) {
  if (bytes.size() < kMagicSize + 4 || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    fail(path, "not a .npy file (bad magic string)");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0;
  std::size_t prefix = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    prefix = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail(path, "truncated header");
    for (int k = 3; k >= 0; --k)
      header_len = (header_len << 8) | static_cast<unsigned char>(bytes[8 + k]);
    prefix = 12;
  } else {
    fail(path, "unsupported .npy format version " + std::to_string(major));
  }
  if (bytes.size() < prefix + header_len) fail(path, "truncated header");
  const std::string dict = bytes.substr(prefix, header_len);

  Header header;
  header.data_offset = prefix + header_len;
  std::smatch match;
  if (!std::regex_search(dict, match, std::regex("'descr'\\s*:\\s*'([^']*)'"))) {
    fail(path, "header has no 'descr'");
  }
  header.descr = match[1];
  if (!std::regex_search(dict, match, std::regex("'fortran_order'\\s*:\\s*(True|False)"))) {
    fail(path, "header has no 'fortran_order'");
  }
  header.fortran_order = match[1] == "True";
  if (!std::regex_search(dict, match, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)"))) {
    fail(path, "header has no 'shape'");
  }
  const std::string dims = match[1];
  const std::regex number("\\d+");
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), number);
       it != std::sregex_iterator(); ++it) {
    try {
      header.shape.push_back(std::stoull(it->str()));
    } catch (const std::out_of_range&) {
      fail(path, "shape: dimension " + it->str() + " is too large");
    }
  }
  return header;
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) {
    text += (k ? ", " : "") + std::to_string(shape[k]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

// The payload after the header, checked against the declared size.
const char* payload(const std::string& path, const std::string& bytes, const Header& header,
                    std::size_t item_size) {
  std::size_t expected = item_size;
  for (std::size_t n : header.shape) {
    if (__builtin_mul_overflow(expected, n, &expected)) {
      fail(path, "shape " + shape_text(header.shape) + " is too large");
    }
  }
  const std::size_t found = bytes.size() - header.data_offset;
  if (found < expected) {
    fail(path, "truncated: shape " + shape_text(header.shape) + " needs " +
                   std::to_string(expected) + " data bytes, file has " + std::to_string(found));
  }
  return bytes.data() + header.data_offset;
}

void check_c_order(const std::string& path, const Header& header) {
  if (header.fortran_order) fail(path, "Fortran order is not supported; save with C order");
}

template <typename Scalar>
EmbeddingMatrix<Scalar> copy_matrix(const char* data, std::size_t rows, std::size_t cols) {
  EmbeddingMatrix<Scalar> matrix(rows, cols);
  if (rows && cols) std::memcpy(matrix.data(), data, rows * cols * sizeof(Scalar));
  return matrix;
}

void write_raw(const std::string& path, const std::string& descr, const void* data,
               std::size_t item_size, const std::vector<std::size_t>& shape) {
  std::string dict =
      "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape_text(shape) + ", }";
  // Magic (6) + version (2) + length (2) + dict + newline, padded to a multiple of 64.
  const std::size_t unpadded = kMagicSize + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::size_t count = 1;
  for (std::size_t n : shape) count *= n;

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw NpyError(path + ": cannot open for writing");
  out.write(kMagic, kMagicSize);
  const char version[2] = {1, 0};
  out.write(version, 2);
  const char length[2] = {static_cast<char>(dict.size() & 0xff),
                          static_cast<char>((dict.size() >> 8) & 0xff)};
  out.write(length, 2);
  out.write(dict.data(), static_cast<std::streamsize>(dict.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(count * item_size));
  if (!out.flush()) throw NpyError(path + ": write failed");
}

}  // namespace

NpyEmbeddings read_embeddings_npy(const std::string& path) {
  const std::string bytes = read_all(path);
  const Header header = parse_header(path, bytes);
  if (header.descr != "<f4" && header.descr != "<f8") {
    fail(path, "dtype '" + header.descr + "' is not supported; expected float32 ('<f4') or " +
                   "float64 ('<f8')");
  }
  if (header.shape.size() != 2) {
    fail(path, "shape " + shape_text(header.shape) + " is not 2-D; expected (frames, dims)");
  }
  check_c_order(path, header);
  const std::size_t rows = header.shape[0];
  const std::size_t cols = header.shape[1];
  if (header.descr == "<f4") {
    return copy_matrix<float>(payload(path, bytes, header, 4), rows, cols);
  }
  return copy_matrix<double>(payload(path, bytes, header, 8), rows, cols);
}

std::vector<std::int64_t> read_int_vector_npy(const std::string& path) {
  const std::string bytes = read_all(path);
  const Header header = parse_header(path, bytes);
  if (header.shape.size() != 1) {
    fail(path, "shape " + shape_text(header.shape) + " is not 1-D");
  }
  check_c_order(path, header);
  if (header.descr != "<i4" && header.descr != "<i8")
    fail(path, "dtype '" + header.descr + "' is not supported; expected int32 or int64");
  const std::size_t item_size = header.descr == "<i4" ? 4 : 8;
  // The payload is checked before the vector is allocated: the shape may be anything.
  const char* data = payload(path, bytes, header, item_size);
  std::vector<std::int64_t> values(header.shape[0]);
  if (item_size == 4) {
    for (std::size_t k = 0; k < values.size(); ++k) {
      std::int32_t v;
      std::memcpy(&v, data + 4 * k, 4);
      values[k] = v;
    }
  } else if (!values.empty()) {
    std::memcpy(values.data(), data, 8 * values.size());
  }
  return values;
}

void write_npy(const std::string& path, const float* data, const std::vector<std::size_t>& shape) {
  write_raw(path, "<f4", data, 4, shape);
}

void write_npy(const std::string& path, const double* data, const std::vector<std::size_t>& shape) {
  write_raw(path, "<f8", data, 8, shape);
}

void write_npy(const std::string& path, const std::int32_t* data,
               const std::vector<std::size_t>& shape) {
  write_raw(path, "<i4", data, 4, shape);
}

void write_embeddings_npy(const std::string& path, const Embeddings& embeddings) {
  write_npy(
      path, embeddings.data(),
      {static_cast<std::size_t>(embeddings.rows()), static_cast<std::size_t>(embeddings.cols())});
}

}  // namespace uvd::io
