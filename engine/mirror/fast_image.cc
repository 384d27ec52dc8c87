#include "engine/mirror/fast_image.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <type_traits>

#include <opencv2/core/hal/intrin.hpp>

#ifdef MT_X86_KERNELS
#include <immintrin.h>
#endif

namespace mt::mirror {

namespace {
std::atomic<bool> g_extensions{true};
}  // namespace

void UseCpuExtensions(bool on) { g_extensions.store(on, std::memory_order_relaxed); }

#ifdef MT_X86_KERNELS
bool CpuHasSsse3() {
  static const bool has = __builtin_cpu_supports("ssse3");
  return has && g_extensions.load(std::memory_order_relaxed);
}
bool CpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has && g_extensions.load(std::memory_order_relaxed);
}
#else
bool CpuHasSsse3() { return false; }
bool CpuHasAvx2() { return false; }
#endif

void AreaDownscale4(const cv::Mat& grey, cv::Mat& out) {
  CV_Assert(grey.type() == CV_8U);
  const int w = grey.cols / 4, h = grey.rows / 4;
  out.create(h, w, CV_8U);
  thread_local std::vector<uint16_t> columns;  // each column's sum over the block's four rows
  columns.resize(static_cast<size_t>(4 * w));
  uint16_t* col = columns.data();
  for (int y = 0; y < h; ++y) {
    const uint8_t* r0 = grey.ptr<uint8_t>(4 * y);
    const uint8_t* r1 = grey.ptr<uint8_t>(4 * y + 1);
    const uint8_t* r2 = grey.ptr<uint8_t>(4 * y + 2);
    const uint8_t* r3 = grey.ptr<uint8_t>(4 * y + 3);
    for (int x = 0; x < 4 * w; ++x) col[x] = static_cast<uint16_t>(r0[x] + r1[x] + r2[x] + r3[x]);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      // Half to even without a branch: a remainder of 8 rounds up only when the quotient is odd.
      const int sum = col[4 * x] + col[4 * x + 1] + col[4 * x + 2] + col[4 * x + 3];
      o[x] = static_cast<uint8_t>((sum + 7 + ((sum >> 4) & 1)) >> 4);
    }
  }
}

#ifdef MT_X86_KERNELS
namespace {

// R - G summed over blocks of an even factor, with SSSE3's pmaddubsw: the
// bytes of a BGR row weighted (0, -1, +1) per channel and added in pairs
// give, per byte pair, its share of R - G. A block's 3 x factor bytes hold
// a whole number of pairs, so a block's sum is the sum of its pairs'
// (integers: exact).
__attribute__((target("ssse3"))) void BlockRedMinusGreenSsse3(const cv::Mat& bgr, int factor, cv::Mat& out,
                                                              std::vector<int16_t>& pair_sums) {
  const int cols = out.cols, rows = out.rows, bytes = 3 * cols * factor, pairs = bytes / 2;
  const int per_block = 3 * factor / 2;
  pair_sums.resize(static_cast<size_t>(pairs));
  int16_t* sums = pair_sums.data();
  // The weight of byte j is that of its channel, j % 3 (B 0, G -1, R +1);
  // a vector at byte 16 k starts at channel (16 k) % 3 = k % 3.
  auto weight = [](int j) { return j % 3 == 0 ? 0 : j % 3 == 1 ? -1 : 1; };
  auto weights = [&](int first_channel) {
    alignas(16) int8_t w[16];
    for (int j = 0; j < 16; ++j) w[j] = static_cast<int8_t>(weight(first_channel + j));
    return _mm_load_si128(reinterpret_cast<const __m128i*>(w));
  };
  const __m128i w0 = weights(0), w1 = weights(1), w2 = weights(2);
  const int vec_bytes = bytes / 48 * 48;
  const float scale = 1.0f / static_cast<float>(factor * factor);
  for (int y = 0; y < rows; ++y) {
    for (int k = 0; k < factor; ++k) {
      const uint8_t* p = bgr.ptr<uint8_t>(y * factor + k);
      int j = 0;
      for (; j < vec_bytes; j += 48) {
        __m128i s0 = _mm_maddubs_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + j)), w0);
        __m128i s1 = _mm_maddubs_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + j + 16)), w1);
        __m128i s2 = _mm_maddubs_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + j + 32)), w2);
        __m128i* d = reinterpret_cast<__m128i*>(sums + j / 2);
        if (k > 0) {
          s0 = _mm_add_epi16(s0, _mm_loadu_si128(d));
          s1 = _mm_add_epi16(s1, _mm_loadu_si128(d + 1));
          s2 = _mm_add_epi16(s2, _mm_loadu_si128(d + 2));
        }
        _mm_storeu_si128(d, s0);
        _mm_storeu_si128(d + 1, s1);
        _mm_storeu_si128(d + 2, s2);
      }
      for (; j < bytes; j += 2) {
        const int v = weight(j) * p[j] + weight(j + 1) * p[j + 1];
        sums[j / 2] = static_cast<int16_t>(k > 0 ? sums[j / 2] + v : v);
      }
    }
    float* o = out.ptr<float>(y);
    if (per_block == 6) {  // factor 4, the detector's: unrolled
      for (int x = 0; x < cols; ++x) {
        const int16_t* q = sums + 6 * x;
        o[x] = static_cast<float>(q[0] + q[1] + q[2] + q[3] + q[4] + q[5]) * scale;
      }
      continue;
    }
    for (int x = 0; x < cols; ++x) {
      int total = 0;
      for (int i = 0; i < per_block; ++i) total += sums[x * per_block + i];
      o[x] = static_cast<float>(total) * scale;
    }
  }
}

}  // namespace
#endif

void BlockMeanRedMinusGreen(const cv::Mat& bgr, int factor, cv::Mat& out, std::vector<int16_t>& row_sums) {
  CV_Assert(bgr.type() == CV_8UC3 && factor >= 1 && factor <= 128);  // a column's sum over a block's rows fits 16 bits
  const int cols = bgr.cols / factor, rows = bgr.rows / factor, w = cols * factor;
  out.create(rows, cols, CV_32F);
#ifdef MT_X86_KERNELS
  if (factor % 2 == 0 && CpuHasSsse3()) {
    BlockRedMinusGreenSsse3(bgr, factor, out, row_sums);
    return;
  }
#endif
  row_sums.resize(static_cast<size_t>(w));
  int16_t* sums = row_sums.data();
  const float scale = 1.0f / static_cast<float>(factor * factor);
  for (int y = 0; y < rows; ++y) {
    // Per column, R - G summed over the block's rows ...
    for (int k = 0; k < factor; ++k) {
      const uint8_t* p = bgr.ptr<uint8_t>(y * factor + k);
      int x = 0;
#if CV_SIMD128
      for (; x + 16 <= w; x += 16) {
        cv::v_uint8x16 b, g, r;
        cv::v_load_deinterleave(p + 3 * x, b, g, r);
        cv::v_uint16x8 r0, r1, g0, g1;
        cv::v_expand(r, r0, r1);
        cv::v_expand(g, g0, g1);
        cv::v_int16x8 d0 = cv::v_reinterpret_as_s16(r0) - cv::v_reinterpret_as_s16(g0);
        cv::v_int16x8 d1 = cv::v_reinterpret_as_s16(r1) - cv::v_reinterpret_as_s16(g1);
        if (k > 0) {
          d0 = d0 + cv::v_load(sums + x);
          d1 = d1 + cv::v_load(sums + x + 8);
        }
        cv::v_store(sums + x, d0);
        cv::v_store(sums + x + 8, d1);
      }
#endif
      for (; x < w; ++x) {
        const int d = p[3 * x + 2] - p[3 * x + 1];
        sums[x] = static_cast<int16_t>(k > 0 ? sums[x] + d : d);
      }
    }
    // ... then over the block's columns.
    float* o = out.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      int total = 0;
      for (int i = 0; i < factor; ++i) total += sums[x * factor + i];
      o[x] = static_cast<float>(total) * scale;
    }
  }
}

#ifdef MT_X86_KERNELS
namespace {

__attribute__((target("avx2"))) inline __m256i Load16(const int16_t* a) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a));
}

// Sobel3x3's two passes over a row, sixteen pixels at a time with AVX2 (the
// same whole-number sums); each returns how many pixels it did.
__attribute__((target("avx2"))) int SobelVerticalAvx2(const uint8_t* u, const uint8_t* m, const uint8_t* d,
                                                      int16_t* smooth, int16_t* diff, int w) {
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    const __m256i u16 = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(u + x)));
    const __m256i m16 = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(m + x)));
    const __m256i d16 = _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(d + x)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(smooth + x),
                        _mm256_add_epi16(_mm256_add_epi16(u16, _mm256_add_epi16(m16, m16)), d16));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(diff + x), _mm256_sub_epi16(d16, u16));
  }
  return x;
}

__attribute__((target("avx2"))) int SobelHorizontalAvx2(const int16_t* smooth, const int16_t* diff, int16_t* ox,
                                                        int16_t* oy, int w) {
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(ox + x), _mm256_sub_epi16(Load16(smooth + x + 1), Load16(smooth + x - 1)));
    const __m256i c = Load16(diff + x);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(oy + x),
                        _mm256_add_epi16(_mm256_add_epi16(Load16(diff + x - 1), _mm256_add_epi16(c, c)), Load16(diff + x + 1)));
  }
  return x;
}

}  // namespace
#endif

void Sobel3x3(const cv::Mat& grey, cv::Mat& dx, cv::Mat& dy, std::vector<int16_t>& rows, bool replicate) {
  CV_Assert(grey.type() == CV_8U);
  const int w = grey.cols, h = grey.rows;
  dx.create(grey.size(), CV_16S);
  dy.create(grey.size(), CV_16S);
  if (w == 0 || h == 0) return;
  // Per row the vertical pass: smooth = up + 2 mid + down (for dx) and
  // diff = down - up (for dy), one reflected column each side.
  rows.resize(static_cast<size_t>(2 * (w + 2)));
  int16_t* smooth = rows.data() + 1;
  int16_t* diff = smooth + w + 2;
  // Reflect 101 (a single row or column reflects onto itself), or replicate.
  const bool reflect = !replicate;
  const int left = reflect && w > 1 ? 1 : 0, right = reflect && w > 1 ? w - 2 : w - 1;
  const int top = reflect && h > 1 ? 1 : 0, bottom = reflect && h > 1 ? h - 2 : h - 1;
  const bool avx2 = CpuHasAvx2();
  for (int y = 0; y < h; ++y) {
    const int yu = y == 0 ? top : y - 1;
    const int yd = y == h - 1 ? bottom : y + 1;
    const uint8_t* u = grey.ptr<uint8_t>(yu);
    const uint8_t* m = grey.ptr<uint8_t>(y);
    const uint8_t* d = grey.ptr<uint8_t>(yd);
    int x = 0;
#ifdef MT_X86_KERNELS
    if (avx2) x = SobelVerticalAvx2(u, m, d, smooth, diff, w);
#endif
#if CV_SIMD128
    for (; x + 16 <= w; x += 16) {
      cv::v_uint16x8 u0, u1, m0, m1, d0, d1;
      cv::v_expand(cv::v_load(u + x), u0, u1);
      cv::v_expand(cv::v_load(m + x), m0, m1);
      cv::v_expand(cv::v_load(d + x), d0, d1);
      cv::v_store(smooth + x, cv::v_reinterpret_as_s16(u0 + (m0 << 1) + d0));
      cv::v_store(smooth + x + 8, cv::v_reinterpret_as_s16(u1 + (m1 << 1) + d1));
      cv::v_store(diff + x, cv::v_reinterpret_as_s16(d0) - cv::v_reinterpret_as_s16(u0));
      cv::v_store(diff + x + 8, cv::v_reinterpret_as_s16(d1) - cv::v_reinterpret_as_s16(u1));
    }
#endif
    for (; x < w; ++x) {
      smooth[x] = static_cast<int16_t>(u[x] + 2 * m[x] + d[x]);
      diff[x] = static_cast<int16_t>(d[x] - u[x]);
    }
    smooth[-1] = smooth[left], smooth[w] = smooth[right];
    diff[-1] = diff[left], diff[w] = diff[right];
    // The horizontal pass: dx = smooth' (-1 0 1), dy = diff smoothed (1 2 1).
    int16_t* ox = dx.ptr<int16_t>(y);
    int16_t* oy = dy.ptr<int16_t>(y);
    x = 0;
#ifdef MT_X86_KERNELS
    if (avx2) x = SobelHorizontalAvx2(smooth, diff, ox, oy, w);
#endif
#if CV_SIMD128
    for (; x + 8 <= w; x += 8) {
      cv::v_store(ox + x, cv::v_load(smooth + x + 1) - cv::v_load(smooth + x - 1));
      cv::v_store(oy + x, cv::v_load(diff + x - 1) + (cv::v_load(diff + x) << 1) + cv::v_load(diff + x + 1));
    }
#endif
    for (; x < w; ++x) {
      ox[x] = static_cast<int16_t>(smooth[x + 1] - smooth[x - 1]);
      oy[x] = static_cast<int16_t>(diff[x - 1] + 2 * diff[x] + diff[x + 1]);
    }
  }
}

namespace {

#if CV_SIMD128
inline cv::v_int16x8 SetAll(int16_t v, cv::v_int16x8) { return cv::v_setall_s16(v); }
inline cv::v_int32x4 SetAll(int32_t v, cv::v_int32x4) { return cv::v_setall_s32(v); }
inline cv::v_int16x8 LoadGradient(const int16_t* g, cv::v_int16x8) { return cv::v_load(g); }
inline cv::v_int32x4 LoadGradient(const int16_t* g, cv::v_int32x4) { return cv::v_load_expand(g); }
#endif

// Canny16's non-maximum suppression of one row (magnitudes c, the rows
// above and below p and n, one spare 0 column each side; gradients xr, yr):
// a kept pixel's map entry m[x] becomes 2 (and goes on the stack) above
// `high`, else 0 (an edge if hysteresis reaches it). T = int32_t: any
// magnitude, four pixels at a time. T = int16_t: L1 magnitudes of gradients
// of at most 16383 (low >= 0), eight at a time, with the direction test in
// 16 bits. The 32-bit test is OpenCV's, ay 2^15 < ax tg22 (across the row)
// and ay 2^15 > ax (tg22 + 2^16) (along the column); with t = ax tg22 / 2^15,
// which is never a whole number for ax > 0 (tg22 is odd), they are ay <=
// floor(t) and ay - 2 ax > floor(t), and floor(t) is the high half of the
// 16-bit product (2 ax) tg22. (ax = ay = 0 has magnitude 0, never above low.)
// A kept pixel q: an edge (2, and onto the stack) when strong, else a
// candidate for hysteresis (0).
inline void Keep(uint8_t* q, bool strong, uint8_t**& stack) {
  if (strong) {
    *q = 2;
    *stack++ = q;
  } else {
    *q = 0;
  }
}

// The kept pixels of a vector's mask bits (1 << shift bits a pixel, the
// lowest of them set for a kept one; `strong` in the same layout) from m.
inline void KeepBits(unsigned bits, unsigned strong, int shift, uint8_t* m, uint8_t**& stack) {
  for (; bits; bits &= bits - 1) {
    const int b = __builtin_ctz(bits);
    Keep(m + (b >> shift), (strong >> b) & 1, stack);
  }
}

#ifdef MT_X86_KERNELS
// The 16-bit suppression sixteen pixels at a time with AVX2, the same
// integer tests as SuppressRow's (below): returns how many pixels of the
// row it did.
__attribute__((target("avx2"))) inline __m256i Above16(__m256i a, __m256i b) { return _mm256_cmpgt_epi16(a, b); }
// a >= b, as not (b > a)
__attribute__((target("avx2"))) inline __m256i AtLeast16(__m256i a, __m256i b) {
  return _mm256_andnot_si256(_mm256_cmpgt_epi16(b, a), _mm256_set1_epi16(-1));
}

__attribute__((target("avx2"))) int SuppressRow16Avx2(const int16_t* p, const int16_t* c, const int16_t* n,
                                                      const int16_t* xr, const int16_t* yr, int w, int low, int high,
                                                      int tg22, uint8_t* m, uint8_t**& stack) {
  const __m256i v_low = _mm256_set1_epi16(static_cast<int16_t>(low));
  const __m256i v_high = _mm256_set1_epi16(static_cast<int16_t>(high));
  const __m256i v_tg22 = _mm256_set1_epi16(static_cast<int16_t>(tg22));
  const __m256i zero = _mm256_setzero_si256();
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    const __m256i v = Load16(c + x);
    const __m256i above_low = _mm256_cmpgt_epi16(v, v_low);
    if (_mm256_testz_si256(above_low, above_low)) continue;
    const __m256i xs = Load16(xr + x), ys = Load16(yr + x);
    const __m256i ax = _mm256_abs_epi16(xs), ay = _mm256_abs_epi16(ys);
    const __m256i ax2 = _mm256_add_epi16(ax, ax), t = _mm256_mulhi_epi16(ax2, v_tg22);
    const __m256i horizontal = _mm256_cmpgt_epi16(_mm256_add_epi16(t, _mm256_set1_epi16(1)), ay);  // ay <= t
    const __m256i vertical = _mm256_cmpgt_epi16(_mm256_sub_epi16(ay, ax2), t);
    const __m256i opposite = _mm256_cmpgt_epi16(zero, _mm256_xor_si256(xs, ys));  // the diagonal runs up-right
    const __m256i keep_h = _mm256_and_si256(Above16(v, Load16(c + x - 1)), AtLeast16(v, Load16(c + x + 1)));
    const __m256i keep_v = _mm256_and_si256(Above16(v, Load16(p + x)), AtLeast16(v, Load16(n + x)));
    const __m256i before = _mm256_blendv_epi8(Load16(p + x - 1), Load16(p + x + 1), opposite);
    const __m256i after = _mm256_blendv_epi8(Load16(n + x + 1), Load16(n + x - 1), opposite);
    const __m256i keep_d = _mm256_and_si256(Above16(v, before), Above16(v, after));
    const __m256i kept = _mm256_and_si256(
        above_low, _mm256_blendv_epi8(_mm256_blendv_epi8(keep_d, keep_v, vertical), keep_h, horizontal));
    // Two mask bits per pixel: the low one of each pair says it.
    unsigned bits = static_cast<unsigned>(_mm256_movemask_epi8(kept)) & 0x55555555u;
    if (!bits) continue;
    const unsigned strong = static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpgt_epi16(v, v_high)));
    KeepBits(bits, strong, 1, m + x, stack);
  }
  return x;
}
#endif

#ifdef MT_X86_KERNELS
// The 32-bit suppression eight pixels at a time with AVX2: OpenCV's test
// in the same 32-bit arithmetic as SuppressRow's four-lane one.
__attribute__((target("avx2"))) int SuppressRow32Avx2(const int32_t* p, const int32_t* c, const int32_t* n,
                                                      const int16_t* xr, const int16_t* yr, int w, int low, int high,
                                                      int tg22, uint8_t* m, uint8_t**& stack) {
  const __m256i v_low = _mm256_set1_epi32(low), v_high = _mm256_set1_epi32(high), v_tg22 = _mm256_set1_epi32(tg22);
  const __m256i zero = _mm256_setzero_si256(), ones = _mm256_set1_epi32(-1);
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + x));
    const __m256i above_low = _mm256_cmpgt_epi32(v, v_low);
    if (_mm256_testz_si256(above_low, above_low)) continue;
    const __m256i xs = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(xr + x)));
    const __m256i ys = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(yr + x)));
    const __m256i ax = _mm256_abs_epi32(xs), ay = _mm256_slli_epi32(_mm256_abs_epi32(ys), 15);
    const __m256i tg22x = _mm256_mullo_epi32(ax, v_tg22), tg67x = _mm256_add_epi32(tg22x, _mm256_slli_epi32(ax, 16));
    const __m256i horizontal = _mm256_cmpgt_epi32(tg22x, ay), vertical = _mm256_cmpgt_epi32(ay, tg67x);
    const __m256i opposite = _mm256_cmpgt_epi32(zero, _mm256_xor_si256(xs, ys));
    const __m256i cl = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + x - 1));
    const __m256i cr = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(c + x + 1));
    const __m256i pu = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + x));
    const __m256i nd = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(n + x));
    const __m256i pl = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + x - 1));
    const __m256i pr = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + x + 1));
    const __m256i nl = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(n + x - 1));
    const __m256i nr = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(n + x + 1));
    const __m256i keep_h = _mm256_and_si256(_mm256_cmpgt_epi32(v, cl), _mm256_andnot_si256(_mm256_cmpgt_epi32(cr, v), ones));
    const __m256i keep_v = _mm256_and_si256(_mm256_cmpgt_epi32(v, pu), _mm256_andnot_si256(_mm256_cmpgt_epi32(nd, v), ones));
    const __m256i before = _mm256_blendv_epi8(pl, pr, opposite), after = _mm256_blendv_epi8(nr, nl, opposite);
    const __m256i keep_d = _mm256_and_si256(_mm256_cmpgt_epi32(v, before), _mm256_cmpgt_epi32(v, after));
    const __m256i kept = _mm256_and_si256(
        above_low, _mm256_blendv_epi8(_mm256_blendv_epi8(keep_d, keep_v, vertical), keep_h, horizontal));
    unsigned bits = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(kept)));
    if (!bits) continue;
    const unsigned strong = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(v, v_high))));
    KeepBits(bits, strong, 0, m + x, stack);
  }
  return x;
}
#endif

template <class T>
void SuppressRow(const T* p, const T* c, const T* n, const int16_t* xr, const int16_t* yr, int w, int low, int high,
                 int tg22, uint8_t* m, uint8_t**& stack, bool avx2) {
  constexpr bool kNarrow = std::is_same_v<T, int16_t>;
  constexpr int kShift = 15;
  int x = 0;
#ifdef MT_X86_KERNELS
  if (avx2) {
    if constexpr (kNarrow)
      x = SuppressRow16Avx2(p, c, n, xr, yr, w, low, high, tg22, m, stack);
    else
      x = SuppressRow32Avx2(p, c, n, xr, yr, w, low, high, tg22, m, stack);
  }
#else
  (void)avx2;
#endif
#if CV_SIMD128
  using V = std::conditional_t<kNarrow, cv::v_int16x8, cv::v_int32x4>;
  const V v_low = SetAll(static_cast<T>(low), V()), v_high = SetAll(static_cast<T>(high), V());
  const V v_tg22 = SetAll(static_cast<T>(tg22), V()), zero = SetAll(T(0), V());
  for (; x + V::nlanes <= w; x += V::nlanes) {
    const V v = cv::v_load(c + x);
    const V above_low = v > v_low;
    if (!cv::v_signmask(above_low)) continue;
    const V xs = LoadGradient(xr + x, V()), ys = LoadGradient(yr + x, V());
    V horizontal, vertical;
    if constexpr (kNarrow) {
      const V ax = cv::v_reinterpret_as_s16(cv::v_abs(xs)), ay = cv::v_reinterpret_as_s16(cv::v_abs(ys));
      const V ax2 = ax + ax, t = cv::v_mul_hi(ax2, v_tg22);
      horizontal = ay <= t, vertical = (ay - ax2) > t;
    } else {
      const V ax = cv::v_reinterpret_as_s32(cv::v_abs(xs)), ay = cv::v_reinterpret_as_s32(cv::v_abs(ys)) << kShift;
      const V tg22x = ax * v_tg22, tg67x = tg22x + (ax << (kShift + 1));
      horizontal = ay < tg22x, vertical = ay > tg67x;
    }
    const V opposite = (xs ^ ys) < zero;  // the diagonal runs up-right
    const V keep_h = (v > cv::v_load(c + x - 1)) & (v >= cv::v_load(c + x + 1));
    const V keep_v = (v > cv::v_load(p + x)) & (v >= cv::v_load(n + x));
    const V before = cv::v_select(opposite, cv::v_load(p + x + 1), cv::v_load(p + x - 1));
    const V after = cv::v_select(opposite, cv::v_load(n + x - 1), cv::v_load(n + x + 1));
    const V keep_d = (v > before) & (v > after);
    const V kept = above_low & cv::v_select(horizontal, keep_h, cv::v_select(vertical, keep_v, keep_d));
    unsigned bits = static_cast<unsigned>(cv::v_signmask(kept));
    if (!bits) continue;
    const unsigned strong = static_cast<unsigned>(cv::v_signmask(kept & (v > v_high)));
    KeepBits(bits, strong, 0, m + x, stack);
  }
#endif
  for (; x < w; ++x) {
    const int v = c[x];
    if (v <= low) continue;
    const int xs = xr[x], ys = yr[x];
    const int ax = std::abs(xs), ay = std::abs(ys);
    bool across, along;
    if constexpr (kNarrow) {
      const int t = (2 * ax * tg22) >> 16;
      across = ay <= t, along = ay - 2 * ax > t;
    } else {
      const int tg22x = ax * tg22, tg67x = tg22x + (ax << (kShift + 1));
      across = (ay << kShift) < tg22x, along = (ay << kShift) > tg67x;
    }
    bool kept;
    if (across) {
      kept = v > c[x - 1] && v >= c[x + 1];
    } else if (along) {
      kept = v > p[x] && v >= n[x];
    } else {
      const int sg = (xs ^ ys) < 0 ? -1 : 1;
      kept = v > p[x - sg] && v > n[x + sg];
    }
    if (kept) Keep(m + x, v > high, stack);
  }
}

// Every row's magnitude (three rows kept in `rows`, one spare column each
// side) and suppression into the map (one border all round).
template <class T>
void Suppress(const cv::Mat& dx, const cv::Mat& dy, bool l2, int low, int high, std::vector<T>& rows_buffer,
              std::vector<uint8_t>& map, uint8_t**& stack) {
  const int w = dx.cols, h = dx.rows;
  const std::ptrdiff_t ms = w + 2;
  rows_buffer.assign(static_cast<size_t>(3 * ms), 0);
  T* rows[3] = {rows_buffer.data() + 1, rows_buffer.data() + ms + 1, rows_buffer.data() + 2 * ms + 1};
  auto magnitude_row = [&](int y, T* out) {
    if (y >= h) {
      std::memset(out, 0, static_cast<size_t>(w) * sizeof(T));
      return;
    }
    const int16_t* a = dx.ptr<int16_t>(y);
    const int16_t* b = dy.ptr<int16_t>(y);
    int x = 0;
    if constexpr (std::is_same_v<T, int16_t>) {
#if CV_SIMD128
      for (; x + 8 <= w; x += 8)
        cv::v_store(out + x, cv::v_reinterpret_as_s16(cv::v_abs(cv::v_load(a + x)) + cv::v_abs(cv::v_load(b + x))));
#endif
      for (; x < w; ++x) out[x] = static_cast<int16_t>(std::abs(a[x]) + std::abs(b[x]));
    } else if (l2) {
      for (; x < w; ++x) out[x] = int32_t(a[x]) * a[x] + int32_t(b[x]) * b[x];
    } else {
      for (; x < w; ++x) out[x] = std::abs(int32_t(a[x])) + std::abs(int32_t(b[x]));
    }
  };
  // tan(22.5 deg) in 15-bit fixed point: the gradient's direction is across
  // the row, along the column or one of the diagonals, decided in integers.
  const int tg22 = static_cast<int>(0.4142135623730950488016887242097 * (1 << 15) + 0.5);
  const bool avx2 = CpuHasAvx2();
  magnitude_row(0, rows[1]);
  for (int y = 0; y < h; ++y) {
    magnitude_row(y + 1, rows[2]);
    uint8_t* m = map.data() + ms * (y + 1) + 1;
    std::memset(m - 1, 1, static_cast<size_t>(w + 2));
    SuppressRow<T>(rows[0], rows[1], rows[2], dx.ptr<int16_t>(y), dy.ptr<int16_t>(y), w, low, high, tg22, m, stack,
                   avx2);
    T* t = rows[0];
    rows[0] = rows[1], rows[1] = rows[2], rows[2] = t;
  }
}

}  // namespace

void Canny16(const cv::Mat& dx, const cv::Mat& dy, cv::Mat& edges, double low_t, double high_t, bool l2,
             CannyScratch& s, int max_abs_gradient) {
  CV_Assert(dx.type() == CV_16S && dy.type() == CV_16S && dx.size() == dy.size());
  const int w = dx.cols, h = dx.rows;
  if (low_t > high_t) std::swap(low_t, high_t);
  if (l2) {  // squared, as the magnitude is
    low_t = std::min(32767.0, low_t), high_t = std::min(32767.0, high_t);
    if (low_t > 0) low_t *= low_t;
    if (high_t > 0) high_t *= high_t;
  }
  const int low = cvFloor(low_t), high = cvFloor(high_t);
  const std::ptrdiff_t ms = w + 2;
  s.map.resize(static_cast<size_t>(ms * (h + 2)));
  std::memset(s.map.data(), 1, static_cast<size_t>(ms));
  std::memset(s.map.data() + ms * (h + 1), 1, static_cast<size_t>(ms));
  // The stack in a buffer indexed by a local pointer: a pixel goes on it
  // once at most (its map entry becomes 2 as it does), so it never outgrows
  // the image, and the map's 8-bit stores (which may alias anything) do not
  // make the compiler reload a vector's ends after each one.
  const size_t most = static_cast<size_t>(w) * static_cast<size_t>(h) + 1;
  if (s.stack.size() < most) s.stack.resize(most);
  uint8_t** const bottom = s.stack.data();
  uint8_t** top = bottom;
  if (!l2 && low >= 0 && max_abs_gradient <= 16383)  // L1 magnitudes of at most 32766: in 16 bits
    Suppress<int16_t>(dx, dy, false, std::min(low, 32767), std::min(high, 32767), s.magnitude16, s.map, top);
  else
    Suppress<int32_t>(dx, dy, l2, low, high, s.magnitude, s.map, top);
  // Hysteresis: every candidate 8-connected to an edge pixel is one.
  const std::ptrdiff_t around[8] = {-1, 1, -ms - 1, -ms, -ms + 1, ms - 1, ms, ms + 1};
  while (top != bottom) {
    uint8_t* q = *--top;
    for (std::ptrdiff_t o : around)
      if (!q[o]) q[o] = 2, *top++ = q + o;
  }
  edges.create(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    const uint8_t* m = s.map.data() + ms * (y + 1) + 1;
    uint8_t* e = edges.ptr<uint8_t>(y);
    int x = 0;
#if CV_SIMD128
    const cv::v_uint8x16 two = cv::v_setall_u8(2);
    for (; x + 16 <= w; x += 16) cv::v_store(e + x, cv::v_load(m + x) == two);
#endif
    for (; x < w; ++x) e[x] = m[x] == 2 ? 255 : 0;
  }
}

}  // namespace mt::mirror
