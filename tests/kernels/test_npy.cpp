// .npy reading and writing, and atomic file writes, checked against byte layouts written by
// hand from the NumPy format specification (numpy itself is not needed to run this).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/npy.hpp"
#include "rcnav/kernels/random.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_npy {

namespace fs = std::filesystem;
using rcnav::InvalidArgument;
using rcnav::IoError;
using rcnav::npy::Array;

namespace {

// A fresh folder per test case, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    path = rcnav::test::unique_temp_path("npy");
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path operator/(const std::string& name) const { return path / name; }
};

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

template <class T>
std::string raw(const std::vector<T>& values) {
  std::string s(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(s.data(), values.data(), s.size());
  return s;
}

// A .npy file as the spec lays it out: magic, version, little-endian header length (2 bytes
// for 1.0, 4 for 2.0/3.0), the dict text padded with spaces and a final '\n' so that the
// data starts on a multiple of 64 bytes, then the data.
std::string npy_bytes(const std::string& dict, const std::string& data, int major = 1) {
  const std::size_t prefix = major == 1 ? 10 : 12;
  std::string header = dict;
  const std::size_t total = prefix + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(major);
  out += '\0';
  const std::size_t len = header.size();
  for (std::size_t i = 0; i < prefix - 8; ++i) out += static_cast<char>((len >> (8 * i)) & 0xff);
  return out + header + data;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Runs f and returns the InvalidArgument message (fails the test if nothing is thrown).
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  FAIL("expected InvalidArgument");
  return {};
}

}  // namespace

TEST_CASE("the writer produces numpy's exact bytes for a small float64 array", "[npy]") {
  // np.save('a.npy', np.array([[1., 2., 3.], [4., 5., 6.]])) writes this file: version 1.0,
  // header length 118 (0x76), data at offset 128.
  std::string expected("\x93NUMPY\x01\x00\x76\x00", 10);
  expected += "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }";
  expected += std::string(58, ' ') + "\n";
  REQUIRE(expected.size() == 128);
  expected += raw(std::vector<double>{1, 2, 3, 4, 5, 6});

  rcnav::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  TempDir dir;
  rcnav::npy::save_matrix(dir / "a.npy", m);
  CHECK(read_bytes(dir / "a.npy") == expected);
  CHECK(rcnav::npy::encode(rcnav::npy::from_matrix(m)) == expected);
}

TEST_CASE("1-D and 0-D shapes are written as numpy writes them", "[npy]") {
  Array v{{3}, {1.5, -2.5, 4}};
  const std::string bytes = rcnav::npy::encode(v);
  CHECK(contains(bytes, "'shape': (3,), }"));
  Array s{{}, {7.25}};
  const std::string sb = rcnav::npy::encode(s);
  CHECK(contains(sb, "'shape': (), }"));
  CHECK(sb.size() == 128 + 8);  // 66 header bytes rounded up to 128, one double
}

TEST_CASE("round trips keep shapes and values exactly", "[npy]") {
  TempDir dir;
  rcnav::Rng rng(11);
  SECTION("2-D matrix") {
    rcnav::MatrixXd m(7, 5);
    for (auto i = 0; i < m.size(); ++i) m.data()[i] = rng.normal() * 1e3;
    m(0, 0) = std::numeric_limits<double>::denorm_min();
    m(1, 1) = -0.0;
    rcnav::npy::save_matrix(dir / "m.npy", m);
    const rcnav::MatrixXd back = rcnav::npy::load_matrix(dir / "m.npy");
    REQUIRE(back.rows() == 7);
    REQUIRE(back.cols() == 5);
    CHECK(back == m);
    CHECK(std::signbit(back(1, 1)));
    const Array a = rcnav::npy::load(dir / "m.npy");
    CHECK(a.shape == std::vector<std::size_t>{7, 5});
    CHECK(a.data[1] == m(0, 1));  // C order: second element is row 0, column 1
  }
  SECTION("a matrix large enough for huge pages (9 MB) loads exactly") {
    rcnav::MatrixXd m(1200, 1000);
    for (auto i = 0; i < m.size(); ++i) m.data()[i] = rng.normal();
    rcnav::npy::save_matrix(dir / "big.npy", m);
    CHECK(rcnav::npy::load_matrix(dir / "big.npy") == m);
  }
  SECTION("1-D vector loads as a column") {
    rcnav::VectorXd v(4);
    v << 1, -2, 3.5, 1e-300;
    rcnav::npy::save_vector(dir / "v.npy", v);
    CHECK(rcnav::npy::load(dir / "v.npy").shape == std::vector<std::size_t>{4});
    const rcnav::MatrixXd m = rcnav::npy::load_matrix(dir / "v.npy");
    REQUIRE(m.rows() == 4);
    REQUIRE(m.cols() == 1);
    CHECK(m.col(0) == v);
  }
  SECTION("0-D scalar loads as 1 x 1") {
    rcnav::npy::save(dir / "s.npy", Array{{}, {42.5}});
    const Array a = rcnav::npy::load(dir / "s.npy");
    CHECK(a.shape.empty());
    CHECK(a.size() == 1);
    const rcnav::MatrixXd m = rcnav::npy::load_matrix(dir / "s.npy");
    REQUIRE(m.rows() == 1);
    REQUIRE(m.cols() == 1);
    CHECK(m(0, 0) == 42.5);
  }
  SECTION("3-D array round trips as Array, load_matrix refuses it naming the path") {
    Array a{{2, 3, 4}, {}};
    for (int k = 0; k < 24; ++k) a.data.push_back(k * 0.5 - 3);
    rcnav::npy::save(dir / "t.npy", a);
    const Array b = rcnav::npy::load(dir / "t.npy");
    CHECK(b.shape == a.shape);
    CHECK(b.data == a.data);
    const std::string msg = invalid_argument_message([&] { rcnav::npy::load_matrix(dir / "t.npy"); });
    CHECK(contains(msg, (dir / "t.npy").string()));
    CHECK(contains(msg, "(2, 3, 4)"));
  }
  SECTION("matrices larger than one conversion block (about 1 MiB) are streamed correctly") {
    rcnav::MatrixXd m(1000, 300);
    for (auto i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-1, 1);
    rcnav::npy::save_matrix(dir / "big.npy", m);
    CHECK(rcnav::npy::load_matrix(dir / "big.npy") == m);
    CHECK(rcnav::npy::to_matrix(rcnav::npy::load(dir / "big.npy"), "big") == m);
    CHECK(read_bytes(dir / "big.npy") == rcnav::npy::encode(rcnav::npy::from_matrix(m)));
  }
  SECTION("empty arrays") {
    rcnav::npy::save_matrix(dir / "e.npy", rcnav::MatrixXd(0, 3));
    const rcnav::MatrixXd m = rcnav::npy::load_matrix(dir / "e.npy");
    CHECK(m.rows() == 0);
    CHECK(m.cols() == 3);
  }
  SECTION("float32 storage rounds to float") {
    Array a{{3}, {0.1, 1e10 + 1, -2.0}};
    rcnav::npy::save(dir / "f.npy", a, rcnav::npy::StoredType::Float32);
    const std::string bytes = read_bytes(dir / "f.npy");
    CHECK(contains(bytes, "'descr': '<f4'"));
    CHECK(bytes.size() == 128 + 12);  // 128-byte header, 3 floats
    const Array b = rcnav::npy::load(dir / "f.npy");
    for (int k = 0; k < 3; ++k) CHECK(b.data[k] == static_cast<double>(static_cast<float>(a.data[k])));
  }
}

TEST_CASE("row blocks convert between C order and column-major element by element", "[npy]") {
  // Wide enough that the conversion works in several cache-sized strips (2^17 values each).
  const std::size_t rows = 1000, cols = 300;
  Array a{{rows, cols}, std::vector<double>(rows * cols)};
  for (std::size_t k = 0; k < a.data.size(); ++k) a.data[k] = static_cast<double>(k);  // value = C index
  rcnav::MatrixXd block;
  rcnav::npy::copy_rows(a, 437, 500, block, "x");
  REQUIRE(block.rows() == 500);
  REQUIRE(block.cols() == 300);
  bool exact = true;
  for (rcnav::Index r = 0; r < 500; ++r)
    for (rcnav::Index c = 0; c < 300; ++c) exact = exact && block(r, c) == static_cast<double>((437 + r) * 300 + c);
  CHECK(exact);
  CHECK(rcnav::npy::to_matrix(a, "x").middleRows(437, 500) == block);

  Array out{{rows, cols}, std::vector<double>(rows * cols, -1.0)};
  rcnav::npy::write_rows(block, out, 437);
  CHECK(out.data[437 * 300] == a.data[437 * 300]);
  CHECK(out.data[936 * 300 + 299] == a.data[936 * 300 + 299]);
  CHECK(out.data[436 * 300 + 299] == -1.0);  // rows outside the block untouched
  CHECK(out.data[937 * 300] == -1.0);
  CHECK(rcnav::npy::from_matrix(rcnav::npy::to_matrix(a, "x")).data == a.data);

  CHECK_THROWS_WITH(rcnav::npy::copy_rows(a, 900, 200, block, "--in"),
                    Catch::Contains("--in") && Catch::Contains("rows [900, 1100)") && Catch::Contains("1000 rows"));
  CHECK_THROWS_AS(rcnav::npy::write_rows(block, out, 600), InvalidArgument);          // runs past the end
  CHECK_THROWS_AS(rcnav::npy::write_rows(block.leftCols(299), out, 0), InvalidArgument);  // wrong width
}

TEST_CASE("Fortran-order files are reordered to C order", "[npy]") {
  // np.asfortranarray([[1, 2, 3], [4, 5, 6]]) stores column by column: 1 4 2 5 3 6.
  const std::string f2 = npy_bytes("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }",
                                   raw(std::vector<double>{1, 4, 2, 5, 3, 6}));
  const Array a = rcnav::npy::decode(f2, "f2");
  CHECK(a.data == std::vector<double>{1, 2, 3, 4, 5, 6});

  // 3-D (2, 3, 4): element [i, j, k] sits at i + 2 j + 6 k in Fortran order.
  std::vector<double> fdata(24);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) fdata[i + 2 * j + 6 * k] = 100 * i + 10 * j + k;
  const Array b = rcnav::npy::decode(
      npy_bytes("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3, 4), }", raw(fdata)), "f3");
  REQUIRE(b.shape == std::vector<std::size_t>{2, 3, 4});
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) CHECK(b.data[12 * i + 4 * j + k] == 100 * i + 10 * j + k);

  // load_matrix reads Fortran-order float64 in place, other dtypes through conversion.
  TempDir dir;
  write_bytes(dir / "f2.npy", f2);
  rcnav::MatrixXd expected(2, 3);
  expected << 1, 2, 3, 4, 5, 6;
  CHECK(rcnav::npy::load_matrix(dir / "f2.npy") == expected);
  write_bytes(dir / "i4.npy", npy_bytes("{'descr': '<i4', 'fortran_order': True, 'shape': (2, 3), }",
                                        raw(std::vector<std::int32_t>{1, 4, 2, 5, 3, 6})));
  CHECK(rcnav::npy::load_matrix(dir / "i4.npy") == expected);
  write_bytes(dir / "c.npy", npy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }",
                                       raw(std::vector<double>{1, 2, 3, 4, 5, 6})));
  CHECK(rcnav::npy::load_matrix(dir / "c.npy") == expected);

  // 1-D Fortran is the same as C.
  const Array c = rcnav::npy::decode(
      npy_bytes("{'descr': '<i2', 'fortran_order': True, 'shape': (3,), }", raw(std::vector<std::int16_t>{5, -6, 7})),
      "f1");
  CHECK(c.data == std::vector<double>{5, -6, 7});
}

TEST_CASE("every supported dtype converts to double", "[npy]") {
  auto load_one = [](const std::string& descr, const std::string& data, const std::string& shape) {
    return rcnav::npy::decode(
        npy_bytes("{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }", data), descr);
  };
  CHECK(load_one("<f4", raw(std::vector<float>{1.5f, -0.25f}), "(2,)").data == std::vector<double>{1.5, -0.25});
  CHECK(load_one("<i8", raw(std::vector<std::int64_t>{-(1LL << 40), 3}), "(2,)").data ==
        std::vector<double>{-1099511627776.0, 3});
  CHECK(load_one("<i4", raw(std::vector<std::int32_t>{-7, 2147483647}), "(2,)").data ==
        std::vector<double>{-7, 2147483647.0});
  CHECK(load_one("<i2", raw(std::vector<std::int16_t>{-32768, 12}), "(2,)").data == std::vector<double>{-32768, 12});
  CHECK(load_one("|i1", raw(std::vector<std::int8_t>{-128, 127}), "(2,)").data == std::vector<double>{-128, 127});
  CHECK(load_one("|u1", raw(std::vector<std::uint8_t>{255, 0}), "(2,)").data == std::vector<double>{255, 0});
  CHECK(load_one("<u2", raw(std::vector<std::uint16_t>{65535, 1}), "(2,)").data == std::vector<double>{65535, 1});
  CHECK(load_one("<u4", raw(std::vector<std::uint32_t>{4000000000u, 1}), "(2,)").data ==
        std::vector<double>{4000000000.0, 1});
  CHECK(load_one("<u8", raw(std::vector<std::uint64_t>{1ULL << 60, 2}), "(2,)").data ==
        std::vector<double>{1152921504606846976.0, 2});
  CHECK(load_one("|b1", raw(std::vector<std::uint8_t>{1, 0, 1}), "(3,)").data == std::vector<double>{1, 0, 1});
  CHECK(load_one("<f8", raw(std::vector<double>{2.0}), "()").data == std::vector<double>{2.0});
}

TEST_CASE("format versions 2.0 and 3.0 use a 4-byte header length", "[npy]") {
  for (int major : {2, 3}) {
    const Array a = rcnav::npy::decode(
        npy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2), }", raw(std::vector<double>{3, 4}), major),
        "v");
    CHECK(a.shape == std::vector<std::size_t>{1, 2});
    CHECK(a.data == std::vector<double>{3, 4});
  }
  // A header that does not fit 65535 bytes makes the writer switch to version 2.0.
  Array big;
  big.shape.assign(22000, 1);
  big.data = {9.0};
  const std::string bytes = rcnav::npy::encode(big);
  CHECK(bytes[6] == 2);
  CHECK((bytes.size() - 8) % 64 == 0);
  const Array back = rcnav::npy::decode(bytes, "big");
  CHECK(back.shape.size() == 22000);
  CHECK(back.data == std::vector<double>{9.0});
}

TEST_CASE("header dicts in other spellings are accepted", "[npy]") {
  const std::string data = raw(std::vector<double>{1, 2, 3, 4});
  // Key order, double quotes, no trailing comma, Python 2 long suffixes, list shapes.
  for (const char* dict : {"{'fortran_order': False, 'shape': (2, 2), 'descr': '<f8'}",
                           "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (2L, 2L)}",
                           "{ 'descr' : '<f8' , 'fortran_order' : False , 'shape' : ( 2 , 2 , ) , }",
                           "{'descr': '<f8', 'fortran_order': False, 'shape': [2, 2]}"}) {
    const Array a = rcnav::npy::decode(npy_bytes(dict, data), "spelling");
    CHECK(a.shape == std::vector<std::size_t>{2, 2});
    CHECK(a.data == std::vector<double>{1, 2, 3, 4});
  }
}

TEST_CASE("malformed files are rejected with InvalidArgument naming the file", "[npy]") {
  TempDir dir;
  const std::string good = rcnav::npy::encode(Array{{2, 2}, {1, 2, 3, 4}});

  SECTION("every truncation of a valid file") {
    for (std::size_t cut = 0; cut < good.size(); ++cut) {
      const std::string msg = invalid_argument_message([&] { rcnav::npy::decode(good.substr(0, cut), "cut.npy"); });
      CHECK(contains(msg, "cut.npy"));
    }
    const fs::path p = dir / "truncated.npy";
    write_bytes(p, good.substr(0, good.size() - 3));
    const std::string msg = invalid_argument_message([&] { rcnav::npy::load(p); });
    CHECK(contains(msg, p.string()));
    CHECK(contains(msg, "truncated"));
  }
  SECTION("bad magic") {
    std::string bad = good;
    bad[1] = 'X';
    const fs::path p = dir / "magic.npy";
    write_bytes(p, bad);
    const std::string msg = invalid_argument_message([&] { rcnav::npy::load(p); });
    CHECK(contains(msg, p.string()));
    CHECK(contains(msg, "magic"));
    write_bytes(p, "a,b\n1,2\n");
    CHECK_THROWS_AS(rcnav::npy::load(p), InvalidArgument);
  }
  SECTION("trailing bytes after the data") {
    CHECK_THROWS_AS(rcnav::npy::decode(good + "x", "t"), InvalidArgument);
  }
  SECTION("unsupported versions, dtypes and headers") {
    std::string v4 = good;
    v4[6] = 4;
    CHECK(contains(invalid_argument_message([&] { rcnav::npy::decode(v4, "v4"); }), "version"));
    for (const char* descr : {">f8", "<c16", "<f2", "|O", "<U3", ">i4"}) {
      const std::string bytes =
          npy_bytes(std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (0,), }", "");
      const std::string msg = invalid_argument_message([&] { rcnav::npy::decode(bytes, "dt"); });
      CHECK(contains(msg, descr));
    }
    for (const char* dict : {"{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (1,), }",
                             "{'descr': '<f8', 'shape': (1,), }",
                             "{'descr': '<f8', 'fortran_order': 0, 'shape': (1,), }",
                             "{'descr': '<f8', 'fortran_order': False, 'shape': (-1,), }",
                             "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), 'x': True}",
                             "{'descr': '<f8', 'fortran_order': False, 'shape': (1,)",
                             "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999,), }",
                             "{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296), }"}) {
      CHECK_THROWS_AS(rcnav::npy::decode(npy_bytes(dict, raw(std::vector<double>{1})), "hdr"), InvalidArgument);
    }
  }
  SECTION("missing file is an IoError naming the path") {
    const fs::path p = dir / "nope.npy";
    try {
      rcnav::npy::load(p);
      FAIL("expected IoError");
    } catch (const IoError& e) {
      CHECK(contains(e.what(), p.string()));
    }
    CHECK_THROWS_AS(rcnav::npy::load(dir.path), IoError);  // a folder is not a file
  }
}

TEST_CASE("encode and save refuse data that does not match the shape", "[npy]") {
  TempDir dir;
  CHECK_THROWS_AS(rcnav::npy::encode(Array{{2, 2}, {1, 2, 3}}), InvalidArgument);
  CHECK_THROWS_AS(rcnav::npy::save(dir / "x.npy", Array{{3}, {1}}), InvalidArgument);
  CHECK_FALSE(fs::exists(dir / "x.npy"));
}

TEST_CASE("require_finite names the argument and the element", "[npy]") {
  Array a{{2, 3}, {0, 1, 2, 3, 4, 5}};
  CHECK_NOTHROW(rcnav::npy::require_finite(a, "--u"));
  a.data[5] = std::numeric_limits<double>::quiet_NaN();
  std::string msg = invalid_argument_message([&] { rcnav::npy::require_finite(a, "--u"); });
  CHECK(contains(msg, "--u"));
  CHECK(contains(msg, "[1, 2]"));
  a.data[5] = 0;
  a.data[3] = -std::numeric_limits<double>::infinity();
  msg = invalid_argument_message([&] { rcnav::npy::require_finite(a, "--W"); });
  CHECK(contains(msg, "--W"));
  CHECK(contains(msg, "[1, 0]"));
}

TEST_CASE("write_file_atomically replaces whole files and leaves no temporaries", "[atomic]") {
  TempDir dir;
  const fs::path p = dir / "out.txt";
  rcnav::write_file_atomically(p, "first version");
  CHECK(read_bytes(p) == "first version");
  rcnav::write_file_atomically(p, "2");
  CHECK(read_bytes(p) == "2");
  rcnav::write_file_atomically(dir / "empty", "");
  CHECK(fs::file_size(dir / "empty") == 0);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) {
    ++entries;
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  }
  CHECK(entries == 2);

  // A missing folder: IoError naming the path, nothing created.
  const fs::path bad = dir / "no_such_dir" / "x.npy";
  try {
    rcnav::write_file_atomically(bad, "x");
    FAIL("expected IoError");
  } catch (const IoError& e) {
    CHECK(contains(e.what(), bad.string()));
  }
  CHECK_FALSE(fs::exists(dir / "no_such_dir"));
  // Renaming over a folder fails: the temporary is removed and the folder stays.
  fs::create_directory(dir / "folder");
  CHECK_THROWS_AS(rcnav::write_file_atomically(dir / "folder", "x"), IoError);
  CHECK(fs::is_directory(dir / "folder"));
  entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) entries += e.path().filename().string()[0] == '.';
  CHECK(entries == 0);
}

TEST_CASE("a write removes the temporaries that killed writers left, never a live one", "[atomic]") {
  const auto dir = rcnav::test::unique_temp_path("atomic_stale");
  std::filesystem::create_directories(dir);
  const auto p = dir / "X.npy";
  // A pid that cannot be running: above the kernel's pid_max (at most 2^22).
  const auto dead = dir / ".X.npy.tmp-999999999-0";
  const auto live = dir / (".X.npy.tmp-" + std::to_string(::getppid()) + "-0");  // our parent runs
  const auto other = dir / ".Y.npy.tmp-999999999-0";                              // another file's
  const auto odd = dir / ".X.npy.tmp-abc-0";                                      // not a pid
  for (const auto& f : {dead, live, other, odd}) std::ofstream(f) << "partial";
  rcnav::write_file_atomically(p, "new");
  CHECK_FALSE(std::filesystem::exists(dead));
  CHECK(std::filesystem::exists(live));
  CHECK(std::filesystem::exists(other));
  CHECK(std::filesystem::exists(odd));
  std::ifstream in(p);
  std::string text;
  std::getline(in, text);
  CHECK(text == "new");
  std::filesystem::remove_all(dir);
}

TEST_CASE("AtomicFileWriter publishes the file only on commit", "[atomic]") {
  TempDir dir;
  const fs::path p = dir / "stream.bin";
  {
    rcnav::AtomicFileWriter w(p);
    w.write("abc");
    w.write("");
    w.write("def");
    CHECK_FALSE(fs::exists(p));  // nothing visible before commit
    w.commit();
    CHECK_THROWS_AS(w.write("x"), IoError);
  }
  CHECK(read_bytes(p) == "abcdef");
  {
    rcnav::AtomicFileWriter w(p);
    w.write("partial");
    // destroyed without commit, e.g. by an exception
  }
  CHECK(read_bytes(p) == "abcdef");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) entries += e.path().filename() != "stream.bin";
  CHECK(entries == 0);
  CHECK_THROWS_AS(rcnav::AtomicFileWriter(dir / "missing" / "x"), IoError);
}

TEST_CASE("append_line_durably appends whole lines", "[atomic]") {
  TempDir dir;
  const fs::path p = dir / "log.jsonl";
  rcnav::append_line_durably(p, "{\"a\": 1}");
  rcnav::append_line_durably(p, "{\"a\": 2}");
  rcnav::append_line_durably(p, "");
  CHECK(read_bytes(p) == "{\"a\": 1}\n{\"a\": 2}\n\n");
  CHECK_THROWS_AS(rcnav::append_line_durably(p, "two\nlines"), InvalidArgument);
  CHECK(read_bytes(p) == "{\"a\": 1}\n{\"a\": 2}\n\n");
  CHECK_THROWS_AS(rcnav::append_line_durably(dir / "missing" / "log", "x"), IoError);
}

TEST_CASE("append_line_durably keeps a torn last line apart from the next record", "[atomic]") {
  TempDir dir;
  const fs::path p = dir / "log.jsonl";
  rcnav::append_line_durably(p, "{\"a\": 1}");
  { std::ofstream torn(p, std::ios::app | std::ios::binary); torn << "{\"a\": 2, \"ro"; }  // a kill mid-write
  rcnav::append_line_durably(p, "{\"a\": 3}");
  CHECK(read_bytes(p) == "{\"a\": 1}\n{\"a\": 2, \"ro\n{\"a\": 3}\n");
}

}  // namespace rcnav_test_kernels_npy
