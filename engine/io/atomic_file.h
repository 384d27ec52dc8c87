#pragma once
// File writes that never leave a half-written file: write a temporary file
// beside the target, fsync it, rename it over the target, fsync the folder.

#include <string>
#include <string_view>

#include <opencv2/core.hpp>

namespace mt {

// Throws InputError(path, "", reason) when the file cannot be written.
void WriteFileAtomic(const std::string& path, std::string_view bytes);

// Encodes by the path's extension (".png", ".jpg") and writes atomically.
void WriteImageAtomic(const std::string& path, const cv::Mat& image);

// Whole file as text; throws InputError(path, "", "cannot read ...").
std::string ReadTextFile(const std::string& path);

}  // namespace mt
