// SPDX-License-Identifier: MIT
#include "core/io/calib_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <opencv2/core/eigen.hpp>
#include <regex>
#include <sstream>

#include "core/common/errors.h"
#include "core/io/image_io.h"
#include "core/io/read_file.h"

namespace ecvgrasp {
namespace {

bool Has(const cv::FileStorage& fs, const char* key) { return !fs[key].empty(); }

// A plain YAML list, flat ([1, 2, 3]) or nested by rows ([[1, 2], [3, 4]]), as many users
// write by hand instead of OpenCV's !!opencv-matrix.
cv::Mat ReadPlainList(const cv::FileNode& node, const std::filesystem::path& file, const char* key,
                      int rows, int cols) {
  std::vector<double> values;
  int row_count = 0;
  for (const cv::FileNode& item : node) {
    if (item.isSeq()) {
      ++row_count;
      for (const cv::FileNode& v : item) {
        if (!v.isReal() && !v.isInt())
          throw InputError(file.string(), key, "list holds a non-number");
        values.push_back(static_cast<double>(v));
      }
    } else if (item.isReal() || item.isInt()) {
      values.push_back(static_cast<double>(item));
    } else {
      throw InputError(file.string(), key, "list holds a non-number");
    }
  }
  if (values.empty()) return {};
  const int n = static_cast<int>(values.size());
  int r = rows > 0 ? rows : (row_count > 0 ? row_count : 1);
  if (rows <= 0 && cols > 0) r = n / cols;
  if (r <= 0 || n % r != 0)
    throw InputError(file.string(), key, fmt::format("{} values do not fill {} rows", n, r));
  return cv::Mat(values, true).reshape(1, r);
}

cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::filesystem::path& file, const char* key,
                   int rows, int cols) {
  cv::Mat m;
  const cv::FileNode node = fs[key];
  if (node.isSeq()) {
    m = ReadPlainList(node, file, key, rows, cols);
  } else {
    try {
      node >> m;
    } catch (const cv::Exception&) {
      throw InputError(file.string(), key, "not a matrix");
    }
  }
  if (m.empty()) throw InputError(file.string(), key, "missing or not a matrix");
  if ((rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols)) {
    throw InputError(file.string(), key,
                     fmt::format("expected {}x{}, got {}x{}", rows, cols, m.rows, m.cols));
  }
  m.convertTo(m, CV_64F);
  if (!cv::checkRange(m)) throw InputError(file.string(), key, "contains NaN or infinity");
  return m;
}

double ReadNumber(const cv::FileStorage& fs, const std::filesystem::path& file, const char* key) {
  const cv::FileNode n = fs[key];
  if (n.empty()) throw InputError(file.string(), key, "missing");
  if (!n.isReal() && !n.isInt()) throw InputError(file.string(), key, "not a number");
  const double v = static_cast<double>(n);
  if (!std::isfinite(v)) throw InputError(file.string(), key, "not finite");
  return v;
}

cv::Size ReadImageSize(const cv::FileStorage& fs, const std::filesystem::path& file) {
  if (Has(fs, "image_width") || Has(fs, "image_height")) {
    const double w = ReadNumber(fs, file, "image_width");
    const double h = ReadNumber(fs, file, "image_height");
    // Bounded before the cast to int: 4.8e17 was undefined behaviour (found by tests/fuzz).
    if (!(w >= 16 && h >= 16 && w <= kMaxImageSide && h <= kMaxImageSide) || w != std::floor(w) ||
        h != std::floor(h)) {
      throw InputError(file.string(), "image_width",
                       fmt::format("image size must be whole pixels in [16, {}]", kMaxImageSide));
    }
    return {static_cast<int>(w), static_cast<int>(h)};
  }
  throw InputError(file.string(), "image_width", "missing (and image_height)");
}

// A rectified right camera must share the left one's focal lengths and rows; its principal
// point may sit elsewhere along x (doffs = cx_right - cx_left). `fx, fy, cy` are the right
// camera's, compared with the left camera's.
void CheckRightCamera(const PinholeCamera& left, double fx, double fy, double cy,
                      const std::filesystem::path& file, const char* key) {
  const double tol = 1e-6 * left.fx;
  if (std::abs(fx - left.fx) > tol || std::abs(fy - left.fy) > tol) {
    throw InputError(file.string(), key,
                     fmt::format("focal length {} / {} px differs from the left camera's {} / {}: "
                                 "not a rectified pair",
                                 fx, fy, left.fx, left.fy));
  }
  if (std::abs(cy - left.cy) > 1e-3) {
    throw InputError(file.string(), key,
                     fmt::format("principal point row {} px differs from the left camera's {}: "
                                 "rows disagree, not a rectified pair",
                                 cy, left.cy));
  }
}

// The right camera of a rectified P2 = [fx 0 cx' -fx B; 0 fy cy 0; 0 0 1 0]: doffs and baseline.
void ReadP2(const cv::Mat& p2, const PinholeCamera& left, const std::filesystem::path& file,
            StereoRig& rig) {
  CheckRightCamera(left, p2.at<double>(0, 0), p2.at<double>(1, 1), p2.at<double>(1, 2), file, "P2");
  if (std::abs(p2.at<double>(1, 3)) > 1e-9 * std::abs(p2.at<double>(0, 3))) {
    throw InputError(file.string(), "P2", "vertical stereo rigs are not supported");
  }
  if (p2.at<double>(0, 1) != 0 || p2.at<double>(1, 0) != 0 || p2.at<double>(2, 0) != 0 ||
      p2.at<double>(2, 1) != 0 || p2.at<double>(2, 2) != 1 || p2.at<double>(2, 3) != 0) {
    throw InputError(file.string(), "P2",
                     "not a rectified projection [fx 0 cx t; 0 fy cy 0; 0 0 1 0]");
  }
  rig.baseline = -p2.at<double>(0, 3) / p2.at<double>(0, 0);
  rig.doffs = p2.at<double>(0, 2) - left.cx;
}

bool IsMiddleburyCalib(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos) continue;
    return line.compare(start, 5, "cam0=") == 0 || line.compare(start, 5, "cam1=") == 0;
  }
  return false;
}

double ParseNumber(const std::string& text, const std::filesystem::path& file,
                   const std::string& key) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double v = 0;
  std::string rest;
  if (!(in >> v) || (in >> rest) || !std::isfinite(v)) {
    throw InputError(file.string(), key, fmt::format("'{}' is not a finite number", text));
  }
  return v;
}

// Middlebury's calib.txt (stereo datasets 2014 and later): key=value lines; cam0 and cam1 as
// [f 0 cx; 0 f cy; 0 0 1] in px, doffs = cx1 - cx0 (px), baseline (mm), width, height (px),
// and ndisp, isint, vmin, vmax, dyavg, dymax (the dataset's own, not needed here).
CalibrationFile ReadMiddleburyCalib(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::map<std::string, std::string> values;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos) {
      throw InputError(file.string(), fmt::format("line {}", line_number),
                       "expected key=value (Middlebury calib.txt)");
    }
    auto trim = [](std::string t) {
      const size_t a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    const std::string key = trim(line.substr(0, eq));
    static const char* kKnown[] = {"cam0",  "cam1",  "doffs", "baseline", "width", "height",
                                   "ndisp", "isint", "vmin",  "vmax",     "dyavg", "dymax"};
    if (std::find_if(std::begin(kKnown), std::end(kKnown),
                     [&](const char* k) { return key == k; }) == std::end(kKnown)) {
      throw InputError(file.string(), key.empty() ? fmt::format("line {}", line_number) : key,
                       "unknown key (Middlebury calib.txt has cam0, cam1, doffs, baseline, "
                       "width, height, ndisp, isint, vmin, vmax, dyavg, dymax)");
    }
    if (!values.emplace(key, trim(line.substr(eq + 1))).second) {
      throw InputError(file.string(), key, "given twice");
    }
  }
  auto get = [&](const std::string& key) -> const std::string& {
    const auto it = values.find(key);
    if (it == values.end()) throw InputError(file.string(), key, "missing (Middlebury calib.txt)");
    return it->second;
  };
  auto matrix = [&](const std::string& key) {
    std::string t = get(key);
    if (t.size() < 2 || t.front() != '[' || t.back() != ']') {
      throw InputError(file.string(), key, "expected [f 0 cx; 0 f cy; 0 0 1]");
    }
    t = t.substr(1, t.size() - 2);
    std::vector<std::vector<double>> rows(1);
    std::istringstream items(t);
    items.imbue(std::locale::classic());
    std::string item;
    while (items >> item) {
      std::string number;
      for (char ch : item) {
        if (ch == ';') {
          if (!number.empty()) rows.back().push_back(ParseNumber(number, file, key));
          number.clear();
          rows.emplace_back();
        } else {
          number += ch;
        }
      }
      if (!number.empty()) rows.back().push_back(ParseNumber(number, file, key));
    }
    if (rows.size() != 3 || rows[0].size() != 3 || rows[1].size() != 3 || rows[2].size() != 3) {
      throw InputError(file.string(), key, "expected a 3x3 matrix [f 0 cx; 0 f cy; 0 0 1]");
    }
    if (rows[0][1] != 0 || rows[1][0] != 0 || rows[2][0] != 0 || rows[2][1] != 0 ||
        rows[2][2] != 1) {
      throw InputError(file.string(), key, "not a camera matrix [f 0 cx; 0 f cy; 0 0 1]");
    }
    return rows;
  };
  auto whole = [&](const std::string& key) {
    const double v = ParseNumber(get(key), file, key);
    if (v < 16 || v != std::floor(v) || v > 1e6) {
      throw InputError(file.string(), key, "image size must be whole pixels >= 16");
    }
    return static_cast<int>(v);
  };
  CalibrationFile out;
  PinholeCamera cam;
  cam.width = whole("width");
  cam.height = whole("height");
  const auto k0 = matrix("cam0");
  cam.fx = k0[0][0];
  cam.fy = k0[1][1];
  cam.cx = k0[0][2];
  cam.cy = k0[1][2];
  if (!(cam.fx > 0) || !(cam.fy > 0)) {
    throw InputError(file.string(), "cam0", "focal length must be > 0");
  }
  const auto k1 = matrix("cam1");
  CheckRightCamera(cam, k1[0][0], k1[1][1], k1[1][2], file, "cam1");
  const double doffs = ParseNumber(get("doffs"), file, "doffs");
  if (std::abs(doffs - (k1[0][2] - cam.cx)) > 0.01) {
    throw InputError(file.string(), "doffs",
                     fmt::format("{} px disagrees with cam1's cx - cam0's cx = {} px", doffs,
                                 k1[0][2] - cam.cx));
  }
  const double baseline_mm = ParseNumber(get("baseline"), file, "baseline");
  if (!(baseline_mm > 0)) throw InputError(file.string(), "baseline", "must be > 0 mm");
  for (const char* key : {"ndisp", "isint", "vmin", "vmax", "dyavg", "dymax"}) {
    if (values.count(key)) ParseNumber(values.at(key), file, key);
  }
  out.image_size = {cam.width, cam.height};
  out.rig.camera = cam;
  out.rig.baseline = baseline_mm / 1000;
  out.rig.doffs = doffs;
  return out;
}

// OpenCV allocates a matrix of the rows and cols a file states before reading its data: a
// damaged calib.yml ("cols: +") ran out of memory (found by tests/fuzz). Calibration matrices
// are at most 4 x 4, so every rows or cols value must be a small count.
void CheckMatrixSizes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::regex size_key(R"re(^\s*"?(rows|cols)"?\s*:\s*([^,}\s]*))re");
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    std::smatch m;
    if (!std::regex_search(line, m, size_key)) continue;
    const std::string value = m[2];
    if (value.empty() || value.size() > 2 ||
        !std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stoi(value) < 1 || std::stoi(value) > 16) {
      throw InputError(
          file.string(), m[1].str(),
          fmt::format("line {}: '{}' is not a matrix size in [1, 16]", number, OneLine(value)));
    }
  }
}

// calib.yml through OpenCV's FileStorage.
CalibrationFile ReadFileStorageCalib(const std::filesystem::path& file) {
  CheckMatrixSizes(file);
  cv::FileStorage fs;
  try {
    fs.open(file.string(), cv::FileStorage::READ);
  } catch (const cv::Exception&) {
    throw InputError(file.string(), "", "malformed calibration file (OpenCV FileStorage)");
  }
  if (!fs.isOpened()) throw InputError(file.string(), "", "cannot read calibration file");

  CalibrationFile out;
  const cv::Size size = ReadImageSize(fs, file);
  out.image_size = size;
  PinholeCamera cam;
  cam.width = size.width;
  cam.height = size.height;

  if (Has(fs, "K") || Has(fs, "baseline")) {
    const cv::Mat k = ReadMatrix(fs, file, "K", 3, 3);
    cam.fx = k.at<double>(0, 0);
    cam.fy = k.at<double>(1, 1);
    cam.cx = k.at<double>(0, 2);
    cam.cy = k.at<double>(1, 2);
    out.rig.baseline = ReadNumber(fs, file, "baseline");
    if (Has(fs, "P2")) {
      // The right camera's principal point (calib.yml writes P2 beside K): doffs; the
      // baseline must agree with it.
      StereoRig from_p2;
      ReadP2(ReadMatrix(fs, file, "P2", 3, 4), cam, file, from_p2);
      if (std::abs(from_p2.baseline - out.rig.baseline) > 1e-6 * out.rig.baseline) {
        throw InputError(file.string(), "P2",
                         fmt::format("baseline {} m differs from 'baseline' {} m", from_p2.baseline,
                                     out.rig.baseline));
      }
      out.rig.doffs = from_p2.doffs;
    }
  } else if (Has(fs, "P1") && Has(fs, "P2") && !Has(fs, "M1")) {
    // stereoRectify output: P2(0,3) = -fx * B.
    const cv::Mat p1 = ReadMatrix(fs, file, "P1", 3, 4);
    const cv::Mat p2 = ReadMatrix(fs, file, "P2", 3, 4);
    cam.fx = p1.at<double>(0, 0);
    cam.fy = p1.at<double>(1, 1);
    cam.cx = p1.at<double>(0, 2);
    cam.cy = p1.at<double>(1, 2);
    ReadP2(p2, cam, file, out.rig);
  } else if (Has(fs, "M1") || Has(fs, "M2") || Has(fs, "R") || Has(fs, "T")) {
    out.rectified = false;
    out.M1 = ReadMatrix(fs, file, "M1", 3, 3);
    out.M2 = ReadMatrix(fs, file, "M2", 3, 3);
    if (!Has(fs, "D1") || !Has(fs, "D2")) {
      throw InputError(file.string(), Has(fs, "D1") ? "D2" : "D1",
                       "missing: a pair that is not rectified needs distortion coefficients");
    }
    out.D1 = ReadMatrix(fs, file, "D1", 0, 0);
    out.D2 = ReadMatrix(fs, file, "D2", 0, 0);
    out.R = ReadMatrix(fs, file, "R", 3, 3);
    out.T = ReadMatrix(fs, file, "T", 0, 0);
    if (out.T.total() != 3) throw InputError(file.string(), "T", "expected 3 elements");
    out.T = out.T.reshape(1, 3);
    return out;
  } else {
    throw InputError(file.string(), "K",
                     "missing: need K and baseline (rectified), P1 and P2, or M1 D1 M2 D2 R T");
  }

  if (!(cam.fx > 0) || !(cam.fy > 0))
    throw InputError(file.string(), "K", "focal length must be > 0");
  if (!(out.rig.baseline > 0)) {
    throw InputError(file.string(), "baseline", "must be > 0 (right camera along +x of the left)");
  }
  out.rig.camera = cam;
  if (Has(fs, "world_from_cam")) {
    const cv::Mat m = ReadMatrix(fs, file, "world_from_cam", 4, 4);
    Eigen::Matrix4d e;
    cv::cv2eigen(m, e);
    Eigen::Isometry3d t;
    t.matrix() = e;
    out.rig.world_from_cam = t;
  }
  if (Has(fs, "table_plane")) {
    cv::Mat m = ReadMatrix(fs, file, "table_plane", 0, 0);
    if (m.total() != 4) throw InputError(file.string(), "table_plane", "expected [a, b, c, d]");
    m = m.reshape(1, 4);
    Eigen::Vector4d p(m.at<double>(0), m.at<double>(1), m.at<double>(2), m.at<double>(3));
    const double n = p.head<3>().norm();
    if (n < 1e-9) throw InputError(file.string(), "table_plane", "normal is zero");
    out.rig.table_plane_in_cam = p / n;
  }
  return out;
}

}  // namespace

// Calibration files are a few kilobytes; OpenCV's parser holds the whole file.
constexpr std::uintmax_t kMaxCalibrationBytes = 1 << 20;

CalibrationFile ReadCalibration(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string(), "", "calibration file not found");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec || size > kMaxCalibrationBytes) {
    throw InputError(
        file.string(), "",
        fmt::format("calibration file is {}, more than the {} this reader accepts",
                    ByteSize(static_cast<size_t>(size)), ByteSize(kMaxCalibrationBytes)));
  }
  if (IsMiddleburyCalib(file)) return ReadMiddleburyCalib(file);
  // OpenCV's FileStorage throws cv::Exception (a node of the wrong kind) and standard
  // exceptions (std::length_error on a damaged string) from any access: all are the file's
  // fault (found by tests/fuzz).
  try {
    return ReadFileStorageCalib(file);
  } catch (const InputError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw InputError(file.string(), "",
                     "malformed calibration file (OpenCV FileStorage): " + e.err);
  } catch (const std::exception& e) {
    throw InputError(file.string(), "",
                     std::string("malformed calibration file (OpenCV FileStorage): ") + e.what());
  }
}

void WriteCalibration(const std::filesystem::path& file, const StereoRig& rig) {
  cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw WorkError(fmt::format("{}: cannot write calibration", file.string()));
  fs << "image_width" << rig.camera.width;
  fs << "image_height" << rig.camera.height;
  cv::Mat k, p1, p2;
  cv::eigen2cv(rig.camera.K(), k);
  cv::eigen2cv(Eigen::Matrix<double, 3, 4>(rig.P1()), p1);
  cv::eigen2cv(Eigen::Matrix<double, 3, 4>(rig.P2()), p2);
  fs << "K" << k;
  fs << "baseline" << rig.baseline;
  fs << "P1" << p1;
  fs << "P2" << p2;
  if (rig.world_from_cam) {
    cv::Mat m;
    cv::eigen2cv(Eigen::Matrix4d(rig.world_from_cam->matrix()), m);
    fs << "world_from_cam" << m;
  }
  if (rig.table_plane_in_cam) {
    cv::Mat m;
    cv::eigen2cv(Eigen::Vector4d(*rig.table_plane_in_cam), m);
    fs << "table_plane" << m.reshape(1, 1);
  }
}

}  // namespace ecvgrasp
