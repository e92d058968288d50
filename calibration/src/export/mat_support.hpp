// Private to the export area: matio (MAT v5) without the C bookkeeping. Owned variables free
// themselves; a Builder makes numbers, strings (UTF-16 char arrays, as MATLAB writes them),
// cells and structs and remembers the first failure; a Reader walks a struct tree read back and
// names the offending field in its errors ("CAL.mat: probecal_calibration.speeds(2).n_fit:
// expected a numeric scalar").
#pragma once

#include <matio.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::calibration::mat {

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarDeleter>;

struct FileCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
using File = std::unique_ptr<mat_t, FileCloser>;

// A struct field being built. The value is mutable so that a braced list of fields (whose
// elements are const) can still hand its variables over to the struct.
struct Field {
  Field(const char* field_name, Var field_value)
      : name(field_name), value(std::move(field_value)) {}
  const char* name;
  mutable Var value;
};

class Builder {
 public:
  Var Number(double v);
  Var Optional(const std::optional<double>& v);  // [] when not given
  Var Empty();                                   // 0x0 double
  Var Matrix(const double* column_major, std::size_t rows, std::size_t cols);
  Var Row(std::span<const double> v) { return Matrix(v.data(), 1, v.size()); }
  Var Column(std::span<const double> v) { return Matrix(v.data(), v.size(), 1); }
  Var Text(std::string_view utf8, std::string_view what);  // `what` names it in errors
  Var Cell(std::vector<Var> items);                        // 1 x n
  Var Struct(std::initializer_list<Field> fields, const char* name = nullptr);  // 1 x 1
  Var Struct(const std::vector<Field>& fields, const char* name = nullptr);
  // 1 x n from 1 x 1 structs whose fields are exactly `names`, in order.
  Var StructArray(std::span<const char* const> names, std::vector<Var> elements);

  [[nodiscard]] Status status() const;

 private:
  Var Check(matvar_t* v, const char* what);
  Var MakeStruct(std::span<const Field> fields, const char* name);
  std::optional<Error> error_;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] std::unexpected<Error> Fail(const std::string& path, const std::string& what) const;
  // Field `name` of element `index` of struct `s` (path names `s`).
  Result<matvar_t*> Member(matvar_t* s, const std::string& path, const char* name,
                           std::size_t index = 0) const;
  Result<double> Number(matvar_t* s, const std::string& path, const char* name,
                        std::size_t index = 0) const;
  Result<std::optional<double>> Optional(matvar_t* s, const std::string& path, const char* name,
                                         std::size_t index = 0) const;
  // A numeric scalar with an integral value in lo..hi.
  Result<std::int64_t> Integer(matvar_t* s, const std::string& path, const char* name,
                               std::int64_t lo, std::int64_t hi, std::size_t index = 0) const;
  // A real double matrix; `rows`/`cols` < 0 accept any size. Column-major values.
  struct Matrix {
    std::size_t rows = 0, cols = 0;
    std::vector<double> values;
    [[nodiscard]] double operator()(std::size_t r, std::size_t c) const {
      return values[r + c * rows];
    }
  };
  Result<Matrix> Doubles(matvar_t* s, const std::string& path, const char* name, long rows,
                         long cols, std::size_t index = 0) const;
  Result<std::string> Text(matvar_t* s, const std::string& path, const char* name,
                           std::size_t index = 0) const;
  // The char array `v` itself (a cell element, say), named `where` in errors.
  Result<std::string> TextOf(matvar_t* v, const std::string& where) const;
  // Element count of a struct array (or an error when `v` is not a struct).
  Result<std::size_t> StructCount(matvar_t* v, const std::string& path) const;
  [[nodiscard]] static bool IsEmpty(const matvar_t* v) { return Elements(v) == 0; }
  [[nodiscard]] static std::size_t Elements(const matvar_t* v);  // product of the dimensions

  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Element path "name(k)" with k 1-based, as MATLAB indexes.
std::string Indexed(const std::string& path, std::size_t k);

}  // namespace probecal::calibration::mat
