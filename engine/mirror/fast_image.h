#pragma once
// Image kernels of the 2D pipeline, kept bit for bit equal to the OpenCV
// calls they replace (tests/engine/mirror/fast_image_test.cc compares them on
// simulated frames and noise) and faster on this pipeline's images:
// detector_bench times each beside its OpenCV call, and the stages they run in.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

// The SSSE3 and AVX2 paths exist on x86 builds only (elsewhere the
// baseline paths run).
#if defined(__x86_64__) || defined(__i386__)
#define MT_X86_KERNELS 1
#endif

namespace mt::mirror {

// Kernels with a faster path for instructions beyond the x86-64 baseline
// (SSSE3, AVX2) take it when the CPU has them, chosen at run time, and give
// the same result bit for bit. Tests switch the faster paths off to check
// the baseline ones too (process-wide; on by default).
void UseCpuExtensions(bool on);
bool CpuHasSsse3();  // and the faster paths are on
bool CpuHasAvx2();

// cv::resize(grey, out, grey.size() / 4, 0, 0, cv::INTER_AREA) of an 8-bit
// grey image: the mean of each 4x4 block, rounded half to even as OpenCV's
// cvRound does. Columns and rows past the last whole block are ignored.
void AreaDownscale4(const cv::Mat& grey, cv::Mat& out);

// R - G of an 8-bit BGR image at 1/factor of each side: each factor x factor
// block's mean, CV_32F; what cv::resize(R - G as float, ..., INTER_AREA)
// gives for an integer factor (the block's integer sum times 1/factor^2, so
// exact for factors that are powers of two). Columns and rows past the last
// whole block are ignored. `row_sums` is scratch kept by the caller.
void BlockMeanRedMinusGreen(const cv::Mat& bgr, int factor, cv::Mat& out, std::vector<int16_t>& row_sums);

// cv::Sobel(grey, dx, CV_16S, 1, 0, 3) and cv::Sobel(grey, dy, CV_16S, 0, 1,
// 3) of an 8-bit grey image in one pass, the border reflected (101; with
// `replicate`, BORDER_REPLICATE) at the image's own edges (BORDER_ISOLATED:
// for a view, what lies outside it is not used). The sums are exact in 16
// bits, so the result is OpenCV's bit for bit. `rows` is scratch (two padded
// rows), kept by the caller between calls.
void Sobel3x3(const cv::Mat& grey, cv::Mat& dx, cv::Mat& dy, std::vector<int16_t>& rows, bool replicate = false);

// Scratch of Canny16, kept by the caller between frames (no allocation once
// the sizes settle).
struct CannyScratch {
  std::vector<int32_t> magnitude;  // three rows, one spare column each side
  std::vector<int16_t> magnitude16;  // the same in 16 bits (L1 of small gradients)
  std::vector<uint8_t> map;        // 0 maybe an edge, 1 not, 2 an edge; one border all round
  std::vector<uint8_t*> stack;     // edge pixels whose neighbours are still to be looked at (sized to the image once)
};

// cv::Canny(dx, dy, edges, low, high, l2) of 16-bit gradients (outside the
// image the magnitude is 0): non-maximum suppression in four directions,
// then hysteresis over the 8-neighbourhood. Four pixels at a time, and only
// those above `low` individually. When the caller knows every |dx| and |dy|
// is at most max_abs_gradient <= 16383 (a 3x3 Sobel of an 8-bit image: 1020)
// the L1 magnitude fits in 16 bits, and the suppression runs eight pixels at
// a time with the same result.
void Canny16(const cv::Mat& dx, const cv::Mat& dy, cv::Mat& edges, double low, double high, bool l2,
             CannyScratch& scratch, int max_abs_gradient = 32767);

}  // namespace mt::mirror
