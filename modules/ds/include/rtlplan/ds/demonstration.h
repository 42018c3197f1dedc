#pragma once
/// @file
/// Demonstrations of a motion, from the three file formats users have:
///
/// - the authors' `.npy` streams (docs/formats.md §2): `trajectory_data_<task>_orig.npy`
///   holds positions in metres and w-first quaternions, (D, 1, N, 7); its companion
///   `trajectory_data_<task>.npy` holds 1/T per demo (record 3) and the min–max box
///   (record 4). Either file may be given: the `_orig` one reads T from the companion
///   next to it; the standard one is de-normalised with its box;
/// - CSV with a header naming the columns `t,x,y,z` and optionally `qw,qx,qy,qz`
///   (any order, other columns ignored), one row per sample, t in s increasing;
/// - 2-D drawings (`.txt`, the prior work's `Dataset/2D_drawing`): a line
///   `New trajectory` starts each demo, then one `u v` pair (pixels) per line,
///   sampled at a fixed rate. They are mapped onto a plane: centred on their mean,
///   scaled by `drawing_scale` m/px and placed at `drawing_origin`.
///
/// Each demo is resampled to `samples` points uniform in normalised time s = t/T ∈
/// [0, 1], and keeps its duration T. Malformed files give a diagnostic naming the
/// file and the offending record or line and column; nothing is half-loaded. Values are
/// checked where they are read: positions within ±kMaxCoordinate m, quaternions of unit
/// norm (within kQuaternionNormTolerance), at most kMaxDemos demonstrations a file; an
/// authors' `.npy` is exactly its five records (the `_orig` one its two or more), poses 3
/// or 7 wide, and its box's minima below its maxima.
/// Allocates: yes.  Throws: no (std::bad_alloc aside).
#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/math.h"
#include "rtlplan/core/result.h"

namespace rtlplan::ds {

struct Demonstration {
  std::string source;                        ///< file, and "#k" for its k-th demo
  std::vector<Vec3> position;                ///< samples uniform in s ∈ [0, 1], m
  std::vector<Eigen::Vector4d> orientation;  ///< w-first unit quaternions, or empty
  double duration = 0.0;                     ///< T, s
};

/// Resampling takes 2 to this many samples per demonstration (a learned motion is
/// judged by rollouts at every sample: more would take minutes and say nothing new).
inline constexpr int kMaxDemoSamples = 10000;
/// Samples read from memory (FromSamples) are at most this many per demonstration.
inline constexpr std::size_t kMaxDemoRows = 1000000;
/// A file holds at most this many demonstrations (and learning takes at most as many):
/// each is fitted and judged, a hundred thousand would take hours.
inline constexpr std::size_t kMaxDemos = 1000;
/// Positions are in metres within this distance of the robot's base on every axis: a
/// demo in millimetres (or 1e308) is refused at its line, not learned.
inline constexpr double kMaxCoordinate = 100.0;
/// A quaternion read from a file is a unit one, within this (it is normalised after).
inline constexpr double kQuaternionNormTolerance = 0.01;

struct DemoOptions {
  int samples = 200;                            ///< N after resampling (0: keep as read)
  double drawing_scale = 1e-3;                  ///< m per pixel for 2-D drawings
  Vec3 drawing_origin = Vec3(0.45, 0.0, 0.02);  ///< where a drawing's centre goes, m
  double drawing_sample_time = 0.01;            ///< s between drawing samples
};

/// Loads every demonstration of a file; the format follows the extension
/// (.npy, .csv, .txt).
Result<std::vector<Demonstration>> LoadDemonstrations(const std::string& path,
                                                      const DemoOptions& options = {});

/// The parsers behind it, for text already in memory.
Result<std::vector<Demonstration>> ParseCsvDemonstration(std::string_view text,
                                                         std::string_view source,
                                                         const DemoOptions& options = {});
Result<std::vector<Demonstration>> ParseDrawing(std::string_view text, std::string_view source,
                                                const DemoOptions& options = {});

/// A demonstration from timed samples held in memory (a recording, a numpy array):
/// times in s strictly increasing, positions in m, optionally w-first quaternions
/// (empty: none); every value finite; 2 to kMaxDemoRows samples. Resampled as the
/// files are; a mistake names the row (from 0).
Result<std::vector<Demonstration>> FromSamples(std::span<const double> t,
                                               std::span<const Vec3> position,
                                               std::span<const Eigen::Vector4d> orientation,
                                               std::string_view source,
                                               const DemoOptions& options = {});

/// Linear resampling to n points uniform in normalised time (quaternions by
/// normalised interpolation in the hemisphere of the previous sample).
/// @throws std::invalid_argument if n < 2 or the demo has fewer than 2 samples.
Demonstration Resample(const Demonstration& demo, int n);

/// "t,x,y,z[,qw,qx,qy,qz]" CSV of a demo (t = s·T), readable by ParseCsvDemonstration.
std::string ToCsv(const Demonstration& demo);

/// Demos of one task as the authors publish them (docs/formats.md §2), float32:
/// `<dir>/trajectory_data_<task>.npy` (poses normalised by the box, velocities, times,
/// 1/T, box) and `<dir>/trajectory_data_<task>_orig.npy` (raw poses, velocities by
/// differences), readable by LoadDemonstrations. The demos must share one sample count
/// (at least 2); a demo without quaternions is written with the tool pointing down.
/// Returns false, with the reason in `error`, if there is nothing to write or a file
/// cannot be written.
bool WriteAuthorsNpy(const std::string& dir, const std::string& task,
                     const std::vector<Demonstration>& demos, std::string* error = nullptr);

}  // namespace rtlplan::ds
