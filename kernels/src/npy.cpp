#include "rcnav/kernels/npy.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "detail/huge_pages.hpp"
#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"

// The byte decoding below reads little-endian values with memcpy.
static_assert(std::endian::native == std::endian::little, "rcnav's .npy I/O assumes a little-endian host");

namespace rcnav::npy {

namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
constexpr std::size_t kAlignment = 64;  // numpy pads headers so data starts 64-byte aligned

// Messages are one line whatever the file holds: control and non-ASCII bytes become \xNN.
std::string printable(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : text) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

[[noreturn]] void fail(const std::string& name, const std::string& reason) {
  throw InvalidArgument(name + ": " + printable(reason));
}

// --- A tiny parser for the Python literal dict of the header -----------------------------
// Grammar (what numpy writes, plus whitespace and trailing commas anywhere):
//   dict  := '{' (string ':' value ',')* '}'
//   value := string | 'True' | 'False' | tuple
//   tuple := '(' (int ','?)* ')' | '[' ... ']'       int may carry Python 2's 'L' suffix
struct HeaderValue {
  enum class Kind { String, Bool, Shape } kind = Kind::String;
  std::string text;
  bool flag = false;
  std::vector<std::size_t> shape;
};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& name) : s_(text), name_(name) {}

  std::map<std::string, HeaderValue> parse_dict() {
    std::map<std::string, HeaderValue> out;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') { ++pos_; break; }
      std::string key = parse_string();
      expect(':');
      HeaderValue value = parse_value();
      if (!out.emplace(key, std::move(value)).second) bad("duplicate key '" + key + "'");
      skip_space();
      if (peek() == ',') { ++pos_; continue; }
      expect('}');
      break;
    }
    skip_space();
    if (pos_ != s_.size()) bad("unexpected text after the dict");
    return out;
  }

 private:
  std::string_view s_;
  const std::string& name_;
  std::size_t pos_ = 0;

  [[noreturn]] void bad(const std::string& what) const {
    // At most 80 bytes of the header: enough to see the fault, never a screenful of binary.
    const std::string shown(s_.substr(0, 80));
    fail(name_, "malformed .npy header (" + what + "): " + shown + (s_.size() > 80 ? "..." : ""));
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) bad(std::string("expected '") + c + "'");
    ++pos_;
  }
  bool accept_word(std::string_view w) {
    if (s_.substr(pos_, w.size()) == w) { pos_ += w.size(); return true; }
    return false;
  }
  std::string parse_string() {
    skip_space();
    const char quote = peek();
    if (quote != '\'' && quote != '"') bad("expected a quoted string");
    ++pos_;
    const std::size_t begin = pos_;
    while (pos_ < s_.size() && s_[pos_] != quote) {
      if (s_[pos_] == '\\') bad("escapes in strings are not supported");
      ++pos_;
    }
    if (pos_ >= s_.size()) bad("unterminated string");
    std::string out(s_.substr(begin, pos_ - begin));
    ++pos_;
    return out;
  }
  HeaderValue parse_value() {
    skip_space();
    HeaderValue v;
    const char c = peek();
    if (c == '\'' || c == '"') {
      v.kind = HeaderValue::Kind::String;
      v.text = parse_string();
    } else if (accept_word("True")) {
      v.kind = HeaderValue::Kind::Bool;
      v.flag = true;
    } else if (accept_word("False")) {
      v.kind = HeaderValue::Kind::Bool;
      v.flag = false;
    } else if (c == '(' || c == '[') {
      v.kind = HeaderValue::Kind::Shape;
      v.shape = parse_shape(c == '(' ? ')' : ']');
    } else {
      bad("unsupported value");
    }
    return v;
  }
  std::vector<std::size_t> parse_shape(char close) {
    ++pos_;  // the opening bracket
    std::vector<std::size_t> shape;
    while (true) {
      skip_space();
      if (peek() == close) { ++pos_; break; }
      if (peek() < '0' || peek() > '9') bad("shape entries must be non-negative integers");
      std::size_t value = 0;
      while (peek() >= '0' && peek() <= '9') {
        const std::size_t digit = static_cast<std::size_t>(peek() - '0');
        if (value > (std::numeric_limits<std::size_t>::max() - digit) / 10) bad("shape entry too large");
        value = value * 10 + digit;
        ++pos_;
      }
      if (peek() == 'L') ++pos_;
      shape.push_back(value);
      skip_space();
      if (peek() == ',') { ++pos_; continue; }
      if (peek() != close) bad("expected ',' or the end of the shape");
    }
    return shape;
  }
};

// --- dtypes ----------------------------------------------------------------------------
enum class Kind { F8, F4, I8, I4, I2, I1, U8, U4, U2, U1, B1 };

struct Dtype {
  Kind kind;
  std::size_t itemsize;
};

std::optional<Dtype> parse_dtype(const std::string& descr) {
  if (descr.size() < 3) return std::nullopt;
  const char order = descr[0];
  const std::string code = descr.substr(1);
  // One-byte types have no byte order ('|'); multi-byte types must be little-endian.
  // '=' (native) is little-endian here too (see the static_assert above).
  const bool one_byte_ok = order == '|' || order == '<' || order == '=';
  const bool little = order == '<' || order == '=';
  if (code == "i1" && one_byte_ok) return Dtype{Kind::I1, 1};
  if (code == "u1" && one_byte_ok) return Dtype{Kind::U1, 1};
  if (code == "b1" && one_byte_ok) return Dtype{Kind::B1, 1};
  if (!little) return std::nullopt;
  if (code == "f8") return Dtype{Kind::F8, 8};
  if (code == "f4") return Dtype{Kind::F4, 4};
  if (code == "i8") return Dtype{Kind::I8, 8};
  if (code == "i4") return Dtype{Kind::I4, 4};
  if (code == "i2") return Dtype{Kind::I2, 2};
  if (code == "u8") return Dtype{Kind::U8, 8};
  if (code == "u4") return Dtype{Kind::U4, 4};
  if (code == "u2") return Dtype{Kind::U2, 2};
  return std::nullopt;
}

template <class T>
double read_as_double(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double read_element(Kind kind, const char* p) {
  switch (kind) {
    case Kind::F8: return read_as_double<double>(p);
    case Kind::F4: return read_as_double<float>(p);
    case Kind::I8: return read_as_double<std::int64_t>(p);
    case Kind::I4: return read_as_double<std::int32_t>(p);
    case Kind::I2: return read_as_double<std::int16_t>(p);
    case Kind::I1: return read_as_double<std::int8_t>(p);
    case Kind::U8: return read_as_double<std::uint64_t>(p);
    case Kind::U4: return read_as_double<std::uint32_t>(p);
    case Kind::U2: return read_as_double<std::uint16_t>(p);
    case Kind::U1: return read_as_double<std::uint8_t>(p);
    case Kind::B1: return *p != 0 ? 1.0 : 0.0;
  }
  return 0.0;
}

std::uint32_t read_le(const char* p, std::size_t bytes) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

// Product of the shape, or nullopt on overflow.
std::optional<std::size_t> checked_product(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (std::size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d) return std::nullopt;
    n *= d;
  }
  return n;
}

// Reorders Fortran-order (first index fastest) values into C order (last index fastest).
std::vector<double> fortran_to_c(const std::vector<double>& f, const std::vector<std::size_t>& shape) {
  const std::size_t rank = shape.size();
  if (f.empty() || rank < 2) return f;
  std::vector<double> c(f.size());
  // Fortran strides of each axis; walk the C-order multi-index and track the Fortran offset.
  std::vector<std::size_t> stride(rank), index(rank, 0);
  std::size_t s = 1;
  for (std::size_t a = 0; a < rank; ++a) { stride[a] = s; s *= shape[a]; }
  std::size_t offset = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    c[k] = f[offset];
    for (std::size_t a = rank; a-- > 0;) {
      if (++index[a] < shape[a]) { offset += stride[a]; break; }
      offset -= (shape[a] - 1) * stride[a];
      index[a] = 0;
    }
  }
  return c;
}

// --- header ---------------------------------------------------------------------------

struct Header {
  std::vector<std::size_t> shape;
  Dtype dtype{Kind::F8, 8};
  std::string descr;
  bool fortran = false;
  std::size_t data_offset = 0;  // bytes before the data
  std::size_t count = 0;        // number of elements
  std::size_t data_bytes = 0;
};

// From the first bytes of a file: the number of bytes up to the end of the header dict.
// Checks the magic string, the version and that the length field is present.
std::size_t header_size(std::string_view start, std::size_t file_size, const std::string& name) {
  if (start.size() < kMagicSize || start.substr(0, kMagicSize) != std::string_view(kMagic, kMagicSize))
    fail(name, "not a .npy file (bad magic string)");
  if (start.size() < 8) fail(name, "truncated .npy file (no version)");
  const int major = static_cast<unsigned char>(start[6]);
  if (major < 1 || major > 3)
    fail(name, "unsupported .npy format version " + std::to_string(major) + "." +
                   std::to_string(static_cast<unsigned char>(start[7])));
  const std::size_t prefix = major == 1 ? 10 : 12;
  if (start.size() < prefix) fail(name, "truncated .npy file (no header length)");
  const std::size_t header_len = read_le(start.data() + 8, prefix - 8);
  if (file_size < prefix + header_len)
    fail(name, "truncated .npy file (header of " + std::to_string(header_len) + " bytes, file has " +
                   std::to_string(file_size) + " bytes)");
  return prefix + header_len;
}

// `head` holds the first header_size() bytes; `file_size` is the size of the whole file.
Header parse_header(std::string_view head, std::size_t file_size, const std::string& name) {
  const std::size_t prefix = head[6] == 1 ? 10 : 12;
  const auto dict = HeaderParser(head.substr(prefix), name).parse_dict();
  auto field = [&](const char* key, HeaderValue::Kind kind) -> const HeaderValue& {
    const auto it = dict.find(key);
    if (it == dict.end()) fail(name, std::string("malformed .npy header (no '") + key + "')");
    if (it->second.kind != kind) fail(name, std::string("malformed .npy header ('") + key + "' has the wrong type)");
    return it->second;
  };
  Header h;
  h.descr = field("descr", HeaderValue::Kind::String).text;
  h.fortran = field("fortran_order", HeaderValue::Kind::Bool).flag;
  h.shape = field("shape", HeaderValue::Kind::Shape).shape;
  if (dict.size() != 3) fail(name, "malformed .npy header (keys other than descr, fortran_order, shape)");
  const auto dtype = parse_dtype(h.descr);
  if (!dtype)
    fail(name, "unsupported dtype '" + h.descr + "' (supported: little-endian f8 f4 i8 i4 i2 i1 u8 u4 u2 u1 b1)");
  h.dtype = *dtype;
  const auto count = checked_product(h.shape);
  if (!count || *count > std::numeric_limits<std::size_t>::max() / h.dtype.itemsize)
    fail(name, "shape " + shape_string(h.shape) + " is too large");
  h.count = *count;
  h.data_bytes = h.count * h.dtype.itemsize;
  h.data_offset = head.size();
  const std::size_t have = file_size - h.data_offset;
  if (have < h.data_bytes)
    fail(name, "truncated .npy file (shape " + shape_string(h.shape) + " of '" + h.descr + "' needs " +
                   std::to_string(h.data_bytes) + " data bytes, file has " + std::to_string(have) + ")");
  if (have > h.data_bytes)
    fail(name, "corrupt .npy file (" + std::to_string(have - h.data_bytes) + " bytes after the data of shape " +
                   shape_string(h.shape) + ")");
  return h;
}

// The array of a parsed header from its raw little-endian data.
Array convert(const Header& h, const char* data) {
  Array out;
  out.shape = h.shape;
  out.data.resize(h.count);
  if (h.dtype.kind == Kind::F8) {
    if (h.count > 0) std::memcpy(out.data.data(), data, h.data_bytes);
  } else {
    for (std::size_t k = 0; k < h.count; ++k) out.data[k] = read_element(h.dtype.kind, data + k * h.dtype.itemsize);
  }
  if (h.fortran) out.data = fortran_to_c(out.data, out.shape);
  return out;
}

// --- file reading ---------------------------------------------------------------------

class ReadFile {
 public:
  explicit ReadFile(const std::filesystem::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw IoError("cannot open " + path.string() + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) fail_io(errno);
    if (S_ISDIR(st.st_mode)) fail_io(EISDIR);
    size_ = static_cast<std::size_t>(st.st_size);
  }
  ~ReadFile() { ::close(fd_); }
  ReadFile(const ReadFile&) = delete;
  ReadFile& operator=(const ReadFile&) = delete;

  std::size_t size() const noexcept { return size_; }
  // Reads up to n bytes at `offset` into dst; returns the number read (short only at the
  // end of the file).
  std::size_t read_at(std::size_t offset, char* dst, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::pread(fd_, dst + got, n - got, static_cast<off_t>(offset + got));
      if (r < 0) {
        if (errno == EINTR) continue;
        fail_io(errno);
      }
      if (r == 0) break;
      got += static_cast<std::size_t>(r);
    }
    return got;
  }
  // Reads exactly n bytes (fewer: the file shrank while being read).
  void read_exactly_at(std::size_t offset, char* dst, std::size_t n) {
    if (read_at(offset, dst, n) != n)
      throw InvalidArgument(path_.string() + ": truncated .npy file (the file shrank while being read)");
  }

 private:
  [[noreturn]] void fail_io(int err) {
    throw IoError("cannot read " + path_.string() + ": " + std::strerror(err));
  }
  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t size_ = 0;
};

std::string header_text(const std::vector<std::size_t>& shape, StoredType type) {
  return std::string("{'descr': '") + (type == StoredType::Float32 ? "<f4" : "<f8") +
         "', 'fortran_order': False, 'shape': " + shape_string(shape) + ", }";
}

}  // namespace

std::size_t Array::size() const noexcept {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  return n;
}

std::string shape_string(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

Array decode(std::string_view bytes, const std::string& name) {
  const std::size_t head = header_size(bytes, bytes.size(), name);
  const Header h = parse_header(bytes.substr(0, head), bytes.size(), name);
  return convert(h, bytes.data() + h.data_offset);
}

namespace {

// Everything of the file before the data: magic, version, length and the padded dict.
std::string encode_header(const std::vector<std::size_t>& shape, StoredType type) {
  std::string header = header_text(shape, type);
  // Version 1.0 stores the header length in 2 bytes; longer headers need version 2.0.
  std::size_t prefix = 10;
  std::size_t total = prefix + header.size() + 1;  // + the closing '\n'
  std::size_t padded = (total + kAlignment - 1) / kAlignment * kAlignment;
  int major = 1;
  if (padded - prefix > 0xffff) {
    major = 2;
    prefix = 12;
    total = prefix + header.size() + 1;
    padded = (total + kAlignment - 1) / kAlignment * kAlignment;
  }
  header.append(padded - total, ' ');
  header.push_back('\n');
  const std::size_t header_len = header.size();
  std::string out;
  out.reserve(padded);
  out.append(kMagic, kMagicSize);
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  for (std::size_t i = 0; i < prefix - 8; ++i) out.push_back(static_cast<char>((header_len >> (8 * i)) & 0xff));
  return out + header;
}

// The same for an array, after checking that its data fits its shape.
std::string encode_header(const Array& array, StoredType type) {
  const auto count = checked_product(array.shape);
  if (!count || *count != array.data.size())
    throw InvalidArgument("npy::encode: data has " + std::to_string(array.data.size()) +
                          " values, shape " + shape_string(array.shape) + " needs " +
                          (count ? std::to_string(*count) : std::string("too many")));
  return encode_header(array.shape, type);
}

// Rows per block when converting between row-major file data and column-major matrices:
// about 1 MiB at a time, so large matrices never need a second full-size buffer.
Index rows_per_block(Index cols) { return std::max<Index>(1, (Index{1} << 17) / std::max<Index>(1, cols)); }

std::string encode_float32(const Array& array) {
  std::string out(array.data.size() * 4, '\0');
  for (std::size_t k = 0; k < array.data.size(); ++k) {
    const float f = static_cast<float>(array.data[k]);
    std::memcpy(out.data() + 4 * k, &f, 4);
  }
  return out;
}

std::string_view float64_bytes(const Array& array) {
  return {reinterpret_cast<const char*>(array.data.data()), array.data.size() * sizeof(double)};
}

}  // namespace

std::string encode(const Array& array, StoredType type) {
  std::string out = encode_header(array, type);
  if (type == StoredType::Float32)
    out += encode_float32(array);
  else
    out += float64_bytes(array);
  return out;
}

namespace {

// Reads and parses the header of an open file.
Header read_header(ReadFile& file, const std::string& name) {
  std::string head(std::min<std::size_t>(file.size(), 12), '\0');
  head.resize(file.read_at(0, head.data(), head.size()));
  head.resize(header_size(head, file.size(), name));
  file.read_exactly_at(0, head.data(), head.size());
  return parse_header(head, file.size(), name);
}

Array read_array(ReadFile& file, const Header& h) {
  if (h.dtype.kind == Kind::F8 && !h.fortran) {
    Array out;
    out.shape = h.shape;
    out.data.resize(h.count);
    file.read_exactly_at(h.data_offset, reinterpret_cast<char*>(out.data.data()), h.data_bytes);
    return out;
  }
  std::string raw(h.data_bytes, '\0');
  file.read_exactly_at(h.data_offset, raw.data(), raw.size());
  return convert(h, raw.data());
}

}  // namespace

Array load(const std::filesystem::path& path) {
  // Header first, then the data straight into its final place: one pass over the data and
  // no second copy of a large file in memory.
  ReadFile file(path);
  return read_array(file, read_header(file, path.string()));
}

MatrixXd load_matrix(const std::filesystem::path& path) {
  const std::string name = path.string();
  ReadFile file(path);
  const Header h = read_header(file, name);
  if (h.shape.size() > 2) fail(name, "expected a 1-D or 2-D array, got shape " + shape_string(h.shape));
  if (h.dtype.kind != Kind::F8) return to_matrix(read_array(file, h), name);
  const Index rows = h.shape.empty() ? 1 : static_cast<Index>(h.shape[0]);
  const Index cols = h.shape.size() == 2 ? static_cast<Index>(h.shape[1]) : 1;
  MatrixXd m(rows, cols);
  kernels::detail::advise_huge_pages(m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
  if (h.fortran || cols == 1 || rows == 1) {
    // The file already holds the column-major layout: read it in place.
    file.read_exactly_at(h.data_offset, reinterpret_cast<char*>(m.data()), h.data_bytes);
    return m;
  }
  // C order: blocks of rows through a small row-major buffer.
  const Index block = rows_per_block(cols);
  RowMajorMatrixX<double> buffer;
  for (Index r = 0; r < rows; r += block) {
    const Index n = std::min(block, rows - r);
    buffer.resize(n, cols);
    const std::size_t offset = h.data_offset + static_cast<std::size_t>(r * cols) * sizeof(double);
    file.read_exactly_at(offset, reinterpret_cast<char*>(buffer.data()), static_cast<std::size_t>(n * cols) * sizeof(double));
    m.middleRows(r, n) = buffer;
  }
  return m;
}

void copy_rows(const Array& array, Index first, Index count, MatrixXd& out, const std::string& name) {
  if (array.shape.size() > 2)
    fail(name, "expected a 1-D or 2-D array, got shape " + shape_string(array.shape));
  const Index rows = array.shape.empty() ? 1 : static_cast<Index>(array.shape[0]);
  const Index cols = array.shape.size() == 2 ? static_cast<Index>(array.shape[1]) : 1;
  if (first < 0 || count < 0 || first + count > rows)
    fail(name, "rows [" + std::to_string(first) + ", " + std::to_string(first + count) +
                   ") are outside its " + std::to_string(rows) + " rows");
  out.resize(count, cols);
  // C order is row-major. One Eigen assignment of a whole tall block walks each column with a
  // stride of a full row (a TLB miss per element on wide arrays: 0.3 GB/s); strips of rows
  // that fit in cache keep the transposing copy near memory speed.
  const Index strip = rows_per_block(cols);
  for (Index r = 0; r < count; r += strip) {
    const Index n = std::min(strip, count - r);
    out.middleRows(r, n) =
        Eigen::Map<const RowMajorMatrixX<double>>(array.data.data() + (first + r) * cols, n, cols);
  }
}

MatrixXd to_matrix(const Array& array, const std::string& name) {
  MatrixXd m;
  copy_rows(array, 0, array.shape.empty() ? 1 : static_cast<Index>(array.shape[0]), m, name);
  return m;
}

void write_rows(const Eigen::Ref<const MatrixXd>& m, Array& array, Index first) {
  const Index rows = array.shape.empty() ? 1 : static_cast<Index>(array.shape[0]);
  const Index cols = array.shape.size() == 2 ? static_cast<Index>(array.shape[1]) : 1;
  if (array.shape.size() > 2 || m.cols() != cols || first < 0 || first + m.rows() > rows ||
      array.data.size() != static_cast<std::size_t>(rows * cols))
    throw InvalidArgument("npy::write_rows: a " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
                          " block at row " + std::to_string(first) + " does not fit an array of shape " +
                          shape_string(array.shape));
  const Index strip = rows_per_block(cols);  // as copy_rows: cache-sized strips
  for (Index r = 0; r < m.rows(); r += strip) {
    const Index n = std::min(strip, m.rows() - r);
    Eigen::Map<RowMajorMatrixX<double>>(array.data.data() + (first + r) * cols, n, cols) = m.middleRows(r, n);
  }
}

Array from_matrix(const Eigen::Ref<const MatrixXd>& m) {
  Array a;
  a.shape = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  a.data.resize(static_cast<std::size_t>(m.size()));
  write_rows(m, a, 0);
  return a;
}

void save(const std::filesystem::path& path, const Array& array, StoredType type) {
  const std::string header = encode_header(array, type);
  if (type == StoredType::Float32)
    write_file_atomically(path, {header, encode_float32(array)});
  else
    write_file_atomically(path, {header, float64_bytes(array)});
}

void save(const std::filesystem::path& path, const Array& array) { save(path, array, StoredType::Float64); }

void save_matrix(const std::filesystem::path& path, const Eigen::Ref<const MatrixXd>& m) {
  // Streamed in blocks of rows (C order), without a full-size row-major copy.
  AtomicFileWriter file(path);
  file.write(encode_header({static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())}, StoredType::Float64));
  const Index block = rows_per_block(m.cols());
  RowMajorMatrixX<double> buffer;
  for (Index r = 0; r < m.rows(); r += block) {
    const Index n = std::min(block, m.rows() - r);
    buffer = m.middleRows(r, n);
    file.write({reinterpret_cast<const char*>(buffer.data()), static_cast<std::size_t>(buffer.size()) * sizeof(double)});
  }
  file.commit();
}

void save_vector(const std::filesystem::path& path, const Eigen::Ref<const VectorXd>& v) {
  Array a;
  a.shape = {static_cast<std::size_t>(v.size())};
  a.data.assign(v.data(), v.data() + v.size());
  save(path, a);
}

void require_finite(const Array& array, const std::string& what) {
  for (std::size_t k = 0; k < array.data.size(); ++k) {
    if (std::isfinite(array.data[k])) continue;
    // Name the element by its multi-index, e.g. [3, 1], so the user can find it.
    std::vector<std::size_t> index(array.shape.size());
    std::size_t rest = k;
    for (std::size_t a = array.shape.size(); a-- > 0;) {
      index[a] = rest % array.shape[a];
      rest /= array.shape[a];
    }
    std::ostringstream msg;
    msg << what << ": non-finite value " << array.data[k] << " at index [";
    for (std::size_t a = 0; a < index.size(); ++a) msg << (a ? ", " : "") << index[a];
    msg << "] of an array of shape " << shape_string(array.shape);
    throw InvalidArgument(msg.str());
  }
}

}  // namespace rcnav::npy
