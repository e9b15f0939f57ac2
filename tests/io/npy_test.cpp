/// @file Tests of the .npy reader and writer, cross-checked against NumPy itself.

#include "daemon/io/npy.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace uvd::io {
namespace {

namespace fs = std::filesystem;

class NpyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("uvd_npy_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs a NumPy snippet with `p` bound to the given path; returns its stdout.
  static std::string numpy(const std::string& code, const std::string& p) {
    const std::string command =
        "/usr/bin/python3 -c \"import numpy as np; p='" + p + "'; " + code + "\"";
    FILE* pipe = popen(command.c_str(), "r");
    std::string out;
    char buffer[256];
    while (pipe && fgets(buffer, sizeof buffer, pipe)) out += buffer;
    EXPECT_EQ(pipe ? pclose(pipe) : -1, 0) << command;
    return out;
  }

  void expect_error(const std::string& file, const std::string& fragment) {
    try {
      read_embeddings_npy(file);
      ADD_FAILURE() << "expected an error for " << file;
    } catch (const NpyError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
};

TEST_F(NpyTest, ReadsNumPyFloat32AndFloat64) {
  const std::string f32 = path("a32.npy");
  numpy("np.save(p, np.arange(12, dtype=np.float32).reshape(3, 4) / 8)", f32);
  const auto a = std::get<Embeddings>(read_embeddings_npy(f32));
  ASSERT_EQ(a.rows(), 3);
  ASSERT_EQ(a.cols(), 4);
  EXPECT_FLOAT_EQ(a(2, 1), 9.0f / 8);
  const std::string f64 = path("a64.npy");
  numpy("np.save(p, np.arange(6, dtype=np.float64).reshape(2, 3) + 0.5)", f64);
  const auto b = std::get<EmbeddingsD>(read_embeddings_npy(f64));
  EXPECT_DOUBLE_EQ(b(1, 2), 5.5);
}

TEST_F(NpyTest, WritesWhatNumPyReads) {
  Embeddings e(2, 3);
  e << 1, 2, 3, 4, 5, 6.5;
  const std::string file = path("w.npy");
  write_embeddings_npy(file, e);
  EXPECT_EQ(numpy("a = np.load(p); print(a.dtype, a.shape, a[1, 2])", file),
            "float32 (2, 3) 6.5\n");
  const std::vector<std::int32_t> labels = {0, 0, 1, 2};
  write_npy(path("l.npy"), labels.data(), {labels.size()});
  EXPECT_EQ(numpy("a = np.load(p); print(a.dtype, a.tolist())", path("l.npy")),
            "int32 [0, 0, 1, 2]\n");
  EXPECT_EQ(read_int_vector_npy(path("l.npy")), (std::vector<std::int64_t>{0, 0, 1, 2}));
}

TEST_F(NpyTest, RejectsOtherDtypesShapesAndOrders) {
  numpy("np.save(p, np.zeros((2, 2), dtype=np.int32))", path("i.npy"));
  expect_error(path("i.npy"), "dtype '<i4'");
  numpy("np.save(p, np.zeros(5, dtype=np.float32))", path("v.npy"));
  expect_error(path("v.npy"), "not 2-D");
  numpy("np.save(p, np.zeros((2, 2, 2), dtype=np.float32))", path("t.npy"));
  expect_error(path("t.npy"), "not 2-D");
  numpy("np.save(p, np.asfortranarray(np.zeros((3, 2), dtype=np.float32)))", path("f.npy"));
  expect_error(path("f.npy"), "Fortran order");
  numpy("np.save(p, np.zeros((2, 2), dtype='>f4'))", path("b.npy"));
  expect_error(path("b.npy"), "dtype '>f4'");
}

TEST_F(NpyTest, RejectsTruncatedAndForeignFiles) {
  numpy("np.save(p, np.zeros((100, 8), dtype=np.float32))", path("full.npy"));
  const auto size = fs::file_size(path("full.npy"));
  fs::copy_file(path("full.npy"), path("cut.npy"));
  fs::resize_file(path("cut.npy"), size - 10);
  expect_error(path("cut.npy"), "truncated");
  fs::resize_file(path("cut.npy"), 20);
  expect_error(path("cut.npy"), "truncated");
  std::ofstream(path("text.npy")) << "hello, this is not numpy";
  expect_error(path("text.npy"), "bad magic");
  expect_error(path("missing.npy"), "cannot open");
}

// A version 1.0 file with this header dictionary and `data_bytes` zero bytes of data.
void write_header(const std::string& file, const std::string& dict, std::size_t data_bytes) {
  std::string header = dict;
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::ofstream out(file, std::ios::binary);
  out << "\x93NUMPY" << '\x01' << '\x00' << static_cast<char>(header.size() & 0xff)
      << static_cast<char>(header.size() >> 8) << header << std::string(data_bytes, '\0');
}

// Found by fuzzing (tests/fuzz/regressions/npy_reader): a shape is checked against the file
// before anything is allocated, and a dimension beyond 64 bits is an NpyError.
TEST_F(NpyTest, RejectsShapesTheFileCannotHoldBeforeAllocating) {
  write_header(path("digits.npy"),
               "{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999999, 2), }",
               8);
  expect_error(path("digits.npy"), "shape: dimension 99999999999999999999999 is too large");
  write_header(path("long.npy"),
               "{'descr': '<i4', 'fortran_order': False, 'shape': (1000000000000,), }", 8);
  try {
    read_int_vector_npy(path("long.npy"));
    ADD_FAILURE() << "expected an error";
  } catch (const NpyError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated: shape (1000000000000,) needs 4000000000000"),
              std::string::npos)
        << e.what();
  }
  write_header(path("ints.npy"), "{'descr': '<i8', 'fortran_order': False, 'shape': (2,), }", 16);
  EXPECT_EQ(read_int_vector_npy(path("ints.npy")), (std::vector<std::int64_t>{0, 0}));
}

}  // namespace
}  // namespace uvd::io
