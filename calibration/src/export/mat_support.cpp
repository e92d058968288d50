// matio helpers (mat_support.hpp): building variables, reading them back with checked types.
#include "mat_support.hpp"

#include <cmath>
#include <cstring>

namespace probecal::calibration::mat {
namespace {

// UTF-8 -> UTF-16 code units; nullopt when the bytes are not valid UTF-8.
std::optional<std::vector<std::uint16_t>> ToUtf16(std::string_view s) {
  std::vector<std::uint16_t> out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    int len = b0 < 0x80           ? 1
              : (b0 >> 5) == 0x6  ? 2
              : (b0 >> 4) == 0xE  ? 3
              : (b0 >> 3) == 0x1E ? 4
                                  : 0;
    if (len == 0 || i + len > s.size()) return std::nullopt;
    std::uint32_t cp = len == 1   ? b0
                       : len == 2 ? (b0 & 0x1F)
                       : len == 3 ? (b0 & 0x0F)
                                  : (b0 & 0x07);
    for (int k = 1; k < len; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b >> 6) != 0x2) return std::nullopt;
      cp = (cp << 6) | (b & 0x3F);
    }
    constexpr std::uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return std::nullopt;
    if (cp >= 0x10000) {
      cp -= 0x10000;
      out.push_back(static_cast<std::uint16_t>(0xD800 + (cp >> 10)));
      out.push_back(static_cast<std::uint16_t>(0xDC00 + (cp & 0x3FF)));
    } else {
      out.push_back(static_cast<std::uint16_t>(cp));
    }
    i += static_cast<std::size_t>(len);
  }
  return out;
}

void AppendUtf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::string FromUtf16(const std::uint16_t* u, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t cp = u[i];
    if (cp >= 0xD800 && cp < 0xDC00 && i + 1 < n && u[i + 1] >= 0xDC00 && u[i + 1] < 0xE000) {
      cp = 0x10000 + ((cp - 0xD800) << 10) + (u[++i] - 0xDC00);
    }
    AppendUtf8(out, cp);
  }
  return out;
}

bool IsNumeric(const matvar_t* v) {
  return v->class_type == MAT_C_DOUBLE && !v->isComplex && v->data_type == MAT_T_DOUBLE;
}

std::size_t Numel(const matvar_t* v) {
  std::size_t n = 1;
  for (int k = 0; k < v->rank; ++k) n *= v->dims[k];
  return n;
}

}  // namespace

Var Builder::Check(matvar_t* v, const char* what) {
  if (!v && !error_) {
    error_ = Error{ErrorCode::kIo, std::string("matio could not create ") + what, {}, 0, -1};
  }
  return Var(v);
}

Var Builder::Matrix(const double* data, std::size_t rows, std::size_t cols) {
  std::size_t dims[2] = {rows, cols};
  // matio copies the data (opt 0); it only reads through the pointer.
  return Check(Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                             rows * cols > 0 ? const_cast<double*>(data) : nullptr, 0),
               "a double matrix");
}

Var Builder::Number(double v) { return Matrix(&v, 1, 1); }
Var Builder::Empty() { return Matrix(nullptr, 0, 0); }
Var Builder::Optional(const std::optional<double>& v) { return v ? Number(*v) : Empty(); }

Var Builder::Text(std::string_view utf8, std::string_view what) {
  auto units = ToUtf16(utf8);
  if (!units) {
    if (!error_) {
      error_ = Error{ErrorCode::kInvalidArgument,
                     std::string(what) + " is not valid UTF-8 and cannot be stored in a MAT file",
                     {},
                     0,
                     -1};
    }
    units.emplace();
  }
  std::size_t dims[2] = {units->empty() ? 0U : 1U, units->size()};
  return Check(Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims,
                             units->empty() ? nullptr : units->data(), 0),
               "a char array");
}

Var Builder::Cell(std::vector<Var> items) {
  std::size_t dims[2] = {1, items.size()};
  Var cell = Check(Mat_VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), "a cell");
  if (!cell) return cell;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (!items[k]) return Check(nullptr, "a cell element");
    Mat_VarSetCell(cell.get(), static_cast<int>(k), items[k].release());
  }
  return cell;
}

Var Builder::Struct(std::initializer_list<Field> fields, const char* name) {
  return MakeStruct(std::span<const Field>(fields.begin(), fields.size()), name);
}

Var Builder::Struct(const std::vector<Field>& fields, const char* name) {
  return MakeStruct(fields, name);
}

Var Builder::MakeStruct(std::span<const Field> fields, const char* name) {
  std::vector<const char*> names;
  for (const auto& f : fields) names.push_back(f.name);
  names.push_back(nullptr);
  const std::size_t dims[2] = {1, 1};
  Var s = Check(Mat_VarCreateStruct2(name, 2, dims, names.data()), "a struct");
  if (!s) return s;
  for (const Field& f : fields) {
    if (!f.value) return Check(nullptr, f.name);
    Mat_VarSetStructFieldByName(s.get(), f.name, 0, f.value.release());
  }
  return s;
}

Var Builder::StructArray(std::span<const char* const> names, std::vector<Var> elements) {
  std::vector<const char*> list(names.begin(), names.end());
  list.push_back(nullptr);
  const std::size_t dims[2] = {1, elements.size()};
  Var array = Check(Mat_VarCreateStruct2(nullptr, 2, dims, list.data()), "a struct array");
  if (!array) return array;
  for (std::size_t k = 0; k < elements.size(); ++k) {
    matvar_t* e = elements[k].get();
    if (!e || Mat_VarGetNumberOfFields(e) != names.size()) return Check(nullptr, "an element");
    char* const* element_names = Mat_VarGetStructFieldnames(e);
    for (std::size_t f = 0; f < names.size(); ++f) {
      if (std::strcmp(element_names[f], names[f]) != 0) return Check(nullptr, names[f]);
      // Move the field from the element to the array: swapping in a placeholder detaches it.
      Var placeholder = Empty();
      if (!placeholder) return placeholder;
      matvar_t* value = Mat_VarSetStructFieldByIndex(e, f, 0, placeholder.release());
      Mat_VarSetStructFieldByIndex(array.get(), f, k, value);
    }
  }
  return array;
}

Status Builder::status() const {
  if (error_) return std::unexpected(*error_);
  return {};
}

std::string Indexed(const std::string& path, std::size_t k) {
  return path + "(" + std::to_string(k + 1) + ")";
}

std::unexpected<Error> Reader::Fail(const std::string& path, const std::string& what) const {
  return std::unexpected(Error{ErrorCode::kParse, path + ": " + what, file_, 0, -1});
}

std::size_t Reader::Elements(const matvar_t* v) { return Numel(v); }

Result<std::size_t> Reader::StructCount(matvar_t* v, const std::string& path) const {
  if (v->class_type != MAT_C_STRUCT) return Fail(path, "expected a struct");
  return Numel(v);
}

Result<matvar_t*> Reader::Member(matvar_t* s, const std::string& path, const char* name,
                                 std::size_t index) const {
  auto n = StructCount(s, path);
  if (!n) return std::unexpected(n.error());
  if (index >= *n) return Fail(path, "has no element " + std::to_string(index + 1));
  matvar_t* f = Mat_VarGetStructFieldByName(s, name, index);
  const std::string where = *n > 1 || index > 0 ? Indexed(path, index) : path;
  if (!f) return Fail(where, std::string("missing field '") + name + "'");
  return f;
}

Result<Reader::Matrix> Reader::Doubles(matvar_t* s, const std::string& path, const char* name,
                                       long rows, long cols, std::size_t index) const {
  auto f = Member(s, path, name, index);
  if (!f) return std::unexpected(f.error());
  const std::string where = path + "." + name;
  matvar_t* v = *f;
  if (v->rank != 2) return Fail(where, "expected a 2-D double matrix");
  Matrix m{v->dims[0], v->dims[1], {}};
  if (m.rows * m.cols > 0 && (!IsNumeric(v) || !v->data)) {
    return Fail(where, "expected a real double matrix");
  }
  if ((rows >= 0 && m.rows != static_cast<std::size_t>(rows)) ||
      (cols >= 0 && m.cols != static_cast<std::size_t>(cols))) {
    return Fail(where, "is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                           ", expected " + (rows < 0 ? "n" : std::to_string(rows)) + "x" +
                           (cols < 0 ? "n" : std::to_string(cols)));
  }
  const auto* data = static_cast<const double*>(v->data);
  m.values.assign(data, data + m.rows * m.cols);
  return m;
}

Result<double> Reader::Number(matvar_t* s, const std::string& path, const char* name,
                              std::size_t index) const {
  auto f = Member(s, path, name, index);
  if (!f) return std::unexpected(f.error());
  if (!IsNumeric(*f) || Numel(*f) != 1 || !(*f)->data) {
    return Fail(path + "." + name, "expected a numeric scalar");
  }
  return *static_cast<const double*>((*f)->data);
}

Result<std::optional<double>> Reader::Optional(matvar_t* s, const std::string& path,
                                               const char* name, std::size_t index) const {
  auto f = Member(s, path, name, index);
  if (!f) return std::unexpected(f.error());
  if (IsEmpty(*f) && (*f)->class_type == MAT_C_DOUBLE) return std::optional<double>{};
  auto v = Number(s, path, name, index);
  if (!v) return Fail(path + "." + name, "expected a numeric scalar or []");
  return std::optional<double>(*v);
}

Result<std::int64_t> Reader::Integer(matvar_t* s, const std::string& path, const char* name,
                                     std::int64_t lo, std::int64_t hi, std::size_t index) const {
  auto v = Number(s, path, name, index);
  if (!v) return std::unexpected(v.error());
  if (!(*v >= static_cast<double>(lo) && *v <= static_cast<double>(hi)) || std::trunc(*v) != *v) {
    return Fail(path + "." + name,
                "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<std::int64_t>(*v);
}

Result<std::string> Reader::Text(matvar_t* s, const std::string& path, const char* name,
                                 std::size_t index) const {
  auto f = Member(s, path, name, index);
  if (!f) return std::unexpected(f.error());
  return TextOf(*f, path + "." + name);
}

Result<std::string> Reader::TextOf(matvar_t* v, const std::string& where) const {
  const std::size_t n = Numel(v);
  if (n == 0 && (v->class_type == MAT_C_CHAR || v->class_type == MAT_C_DOUBLE)) return "";
  if (v->class_type != MAT_C_CHAR || v->rank != 2 || v->dims[0] != 1 || !v->data) {
    return Fail(where, "expected a char row vector");
  }
  switch (v->data_type) {
    case MAT_T_UINT16:
    case MAT_T_UTF16:
      return FromUtf16(static_cast<const std::uint16_t*>(v->data), n);
    case MAT_T_UINT8:
    case MAT_T_INT8:
    case MAT_T_UTF8:
      return std::string(static_cast<const char*>(v->data), v->nbytes);
    default:
      return Fail(where, "unsupported character encoding");
  }
}

}  // namespace probecal::calibration::mat
