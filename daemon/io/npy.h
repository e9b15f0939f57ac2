#pragma once
/// @file Reading and writing NumPy .npy files (format versions 1.0-3.0, little-endian, C order).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd::io {

/// A malformed, unsupported or unreadable .npy file; the message names the file and the reason.
struct NpyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Embeddings read from a .npy file: float32 stays float, float64 stays double.
using NpyEmbeddings = std::variant<Embeddings, EmbeddingsD>;

/// Reads a (L, D) float32 or float64 C-order array. Throws NpyError for any other dtype, shape
/// or order, and for truncated files.
NpyEmbeddings read_embeddings_npy(const std::string& path);

/// Reads a 1-D int32 or int64 array (e.g. labels).
std::vector<std::int64_t> read_int_vector_npy(const std::string& path);

/// Writes a float32 array of the given shape (row-major data).
void write_npy(const std::string& path, const float* data, const std::vector<std::size_t>& shape);
/// Writes a float64 array of the given shape (row-major data).
void write_npy(const std::string& path, const double* data, const std::vector<std::size_t>& shape);
/// Writes an int32 array of the given shape (row-major data).
void write_npy(const std::string& path, const std::int32_t* data,
               const std::vector<std::size_t>& shape);

/// Writes embeddings as a (L, D) float32 array.
void write_embeddings_npy(const std::string& path, const Embeddings& embeddings);

}  // namespace uvd::io
