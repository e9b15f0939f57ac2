#pragma once
/// @file Embedding matrix types shared by every part of uvd.

#include <Eigen/Core>

namespace uvd {

/// Frame embeddings, one row per frame (L x D), row-major like a C-order .npy file.
template <typename Scalar>
using EmbeddingMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Single-precision embeddings, what encoders produce.
using Embeddings = EmbeddingMatrix<float>;
/// Double-precision embeddings, accepted from .npy files of float64.
using EmbeddingsD = EmbeddingMatrix<double>;

/// Read-only view of single-precision embeddings.
using EmbeddingsRef = Eigen::Ref<const Embeddings>;
/// Read-only view of double-precision embeddings.
using EmbeddingsDRef = Eigen::Ref<const EmbeddingsD>;

/// One embedding vector (D).
using Embedding = Eigen::VectorXf;

}  // namespace uvd
