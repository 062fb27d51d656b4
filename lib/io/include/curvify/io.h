// Reading and writing scenes: glTF 2.0 (.gltf, .glb, embedded, Draco, quantized) and
// OBJ + MTL. Every reader validates what it reads before it allocates or indexes and throws
// curvify::Error with a one-line message naming the file and the element.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "curvify/scene.h"

namespace curvify {

// How a reader treats external files, sizes and warnings.
struct ReadOptions {
  // External URIs are resolved inside the asset's own folder only; `..` escapes, absolute
  // paths and schemes other than data: are refused unless this is set.
  bool allow_external_uris = false;
  // Refuse files (and decoded data) larger than this, instead of exhausting the machine.
  std::uint64_t max_bytes = std::uint64_t(4) << 30;
  WarningSink warn;  // may be empty
};

// Reads .gltf, .glb or .obj, chosen by the extension (case-insensitive). The result satisfies
// check_scene and the after-a-read rules of Scene (curvify/scene.h); Scene::source is `file`.
// Throws Error naming the file and the element for anything unreadable or inconsistent.
Scene read_scene(const std::filesystem::path& file, const ReadOptions& options = {});
// read_scene for glTF 2.0 (.gltf with its .bin and images, or .glb), whatever the extension.
Scene read_gltf(const std::filesystem::path& file, const ReadOptions& options = {});
// read_scene for OBJ + MTL: one mesh and node per `o`/`g` group, one primitive per material.
Scene read_obj(const std::filesystem::path& file, const ReadOptions& options = {});

// The external files that reading `file` would open besides it: a glTF's buffers and images
// that are not data: URIs, an OBJ's material libraries and the textures they name, resolved
// against the file's folder (lexically normalized). Unreadable or malformed parts are skipped:
// this is no validation (read_scene is), it tells a tool which files belong to an input, so
// that no output overwrites one of them.
std::vector<std::filesystem::path> referenced_files(const std::filesystem::path& file);

// KHR_draco_mesh_compression on write (off by default; lossy for the quantized attributes).
struct DracoOptions {
  bool enabled = false;
  // Quantization bits of float attributes: 1 to 30; 0 for none (lossless floats); or kAutoBits:
  // the fewest bits whose largest quantization error is at most `precision` times the
  // attribute's largest magnitude (so that POSITION, NORMAL and the 4D attributes keep the
  // invariants of docs/format.md at curvify-inspect's float limits, which allow 4e-6 relative).
  static constexpr int kAutoBits = -1;
  int position_bits = kAutoBits;
  int normal_bits = kAutoBits;
  int texcoord_bits = 12;
  int color_bits = 8;
  int generic_bits = kAutoBits;  // custom attributes (_POSITION4D, _NORMAL4D, _TANGENT4D, ...)
  double precision = 5e-7;       // for kAutoBits
  int speed = 5;                 // Draco encoder speed 0 (slow, small) .. 10 (fast)
};

// EXT_meshopt_compression on write (off by default; an alternative to Draco, never both).
// Lossless: every bufferView of accessor data whose element is a multiple of 4 bytes goes
// through meshoptimizer's vertex codec without filters (so the 4D attributes stay exact
// floats), index views through its index codec (which may rotate a triangle's vertices,
// keeping its winding); the uncompressed views lie in a fallback buffer without data.
struct MeshoptOptions {
  bool enabled = false;
};

// How write_scene lays out its output.
struct WriteOptions {
  DracoOptions draco;
  MeshoptOptions meshopt;
  bool pretty_json = true;  // .gltf only; .glb JSON is compact
  WarningSink warn;
};

// Writes .glb or .gltf (+ one .bin and the images as files), chosen by the extension.
// Output is deterministic (byte-identical for the same scene) and atomic: a temporary file
// in the target folder is renamed over the target, so a reader never sees a partial file.
void write_scene(const Scene& scene, const std::filesystem::path& file,
                 const WriteOptions& options = {});

// Writes `bytes` to `file` atomically (temporary file in the same folder, fsync, rename).
void write_file_atomically(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);

// Ends the process at once with _exit(code) after removing the temporary files of the atomic
// writes in progress on any thread (their targets keep their old contents; none is created or
// renamed after the call began). For a program that is told to stop now (a second SIGINT):
// call it from a normal thread, not from a signal handler (it takes a lock).
[[noreturn]] void exit_removing_temporary_files(int code);

}  // namespace curvify
