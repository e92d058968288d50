#include "fftw_plan.hpp"

#include <limits>
#include <mutex>
#include <new>
#include <string>

namespace probecal::signal::detail {
namespace {

std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

template <class T>
FftwArray<T>::FftwArray(std::size_t n) : size_(n) {
  if (n == 0) return;
  void* p = fftw_malloc(n * sizeof(T));
  if (p == nullptr) throw std::bad_alloc();  // as std::vector would; callers bound n
  data_.reset(static_cast<T*>(p));
  for (std::size_t i = 0; i < n; ++i) new (data_.get() + i) T{};
}

template class FftwArray<double>;
template class FftwArray<std::complex<double>>;

struct RealFft::Plans {
  fftw_plan forward = nullptr;
  fftw_plan inverse = nullptr;
  ~Plans() {
    std::lock_guard lock(PlannerMutex());
    if (forward != nullptr) fftw_destroy_plan(forward);
    if (inverse != nullptr) fftw_destroy_plan(inverse);
  }
};

Result<RealFft> RealFft::Create(std::size_t n) {
  if (n < 2 || n > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "FFT length " + std::to_string(n) + " out of range");
  }
  RealFft fft;
  fft.n_ = n;
  fft.plans_ = std::make_unique<Plans>();
  // Planning arrays: FFTW_ESTIMATE does not write them, but the new-array execute functions
  // require later arrays with the same alignment, which fftw_malloc guarantees.
  FftwArray<double> real(n);
  FftwArray<std::complex<double>> complex(n / 2 + 1);
  auto* c = reinterpret_cast<fftw_complex*>(complex.data());
  const int len = static_cast<int>(n);
  {
    std::lock_guard lock(PlannerMutex());
    fft.plans_->forward = fftw_plan_dft_r2c_1d(len, real.data(), c, FFTW_ESTIMATE);
    fft.plans_->inverse = fftw_plan_dft_c2r_1d(len, c, real.data(), FFTW_ESTIMATE);
  }
  if (fft.plans_->forward == nullptr || fft.plans_->inverse == nullptr) {
    return MakeError(ErrorCode::kNumerical, "FFTW could not plan length " + std::to_string(n));
  }
  return fft;
}

RealFft::RealFft(RealFft&&) noexcept = default;
RealFft& RealFft::operator=(RealFft&&) noexcept = default;
RealFft::~RealFft() = default;

void RealFft::Forward(const double* in, std::complex<double>* out) const {
  fftw_execute_dft_r2c(plans_->forward, const_cast<double*>(in),
                       reinterpret_cast<fftw_complex*>(out));
}

void RealFft::Inverse(std::complex<double>* in, double* out) const {
  fftw_execute_dft_c2r(plans_->inverse, reinterpret_cast<fftw_complex*>(in), out);
}

std::size_t FastFftSize(std::size_t n) {
  if (n <= 2) return 2;
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2U, 3U, 5U}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

}  // namespace probecal::signal::detail
