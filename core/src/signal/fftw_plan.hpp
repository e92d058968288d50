// FFTW3 behind a small RAII layer, private to the signal area. The FFTW planner is not
// thread-safe: plans are created and destroyed under one process-wide mutex (FFTW_ESTIMATE, so
// planning never touches or times the arrays), and executed with the new-array functions
// (fftw_execute_dft_r2c / _c2r), which are thread-safe, on buffers from fftw_malloc so their
// alignment always matches the planning arrays.
#pragma once

#include <fftw3.h>

#include <complex>
#include <cstddef>
#include <memory>

#include "probecal/core/error.hpp"

namespace probecal::signal::detail {

// fftw_malloc'ed array of T (double or std::complex<double>), zero-initialised.
template <class T>
class FftwArray {
 public:
  FftwArray() = default;
  explicit FftwArray(std::size_t n);
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }

 private:
  struct Free {
    void operator()(T* p) const { fftw_free(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0;
};

// A real-to-complex and complex-to-real transform pair of length n (unnormalised, as FFTW: the
// inverse of the forward returns n times the input). Movable, not copyable; const methods are
// safe to call from several threads at once.
class RealFft {
 public:
  static Result<RealFft> Create(std::size_t n);
  RealFft(RealFft&&) noexcept;
  RealFft& operator=(RealFft&&) noexcept;
  ~RealFft();

  [[nodiscard]] std::size_t size() const { return n_; }
  [[nodiscard]] std::size_t bins() const { return n_ / 2 + 1; }
  // in: n doubles; out: n/2+1 complex. Both from FftwArray.
  void Forward(const double* in, std::complex<double>* out) const;
  // in: n/2+1 complex (destroyed); out: n doubles.
  void Inverse(std::complex<double>* in, double* out) const;

 private:
  RealFft() = default;
  struct Plans;
  std::unique_ptr<Plans> plans_;
  std::size_t n_ = 0;
};

// Smallest length >= n whose only prime factors are 2, 3 and 5 (fast for FFTW).
std::size_t FastFftSize(std::size_t n);

}  // namespace probecal::signal::detail
