// The fixture of the hostile glTF/GLB tests (hostile_gltf_test.cpp, hostile_files_test.cpp):
// GLB containers built byte by byte, and a folder to write the broken files into.
#pragma once

#include "io_internal.h"
#include "reliability_support.h"

namespace curvify::reliability {

struct GlbParts {
  std::string json;
  std::vector<std::uint8_t> bin;
  bool with_bin = true;
};

inline void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  append<std::uint32_t>(out, {v});
}
inline void set_u32(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t v) {
  std::memcpy(out.data() + at, &v, 4);
}

inline std::vector<std::uint8_t> make_glb(GlbParts p) {
  while (p.json.size() % 4) p.json.push_back(' ');
  while (p.bin.size() % 4) p.bin.push_back(0);
  std::vector<std::uint8_t> out;
  put_u32(out, 0x46546C67);
  put_u32(out, 2);
  put_u32(out, 0);  // total, below
  put_u32(out, std::uint32_t(p.json.size()));
  put_u32(out, 0x4E4F534A);
  out.insert(out.end(), p.json.begin(), p.json.end());
  if (p.with_bin) {
    put_u32(out, std::uint32_t(p.bin.size()));
    put_u32(out, 0x004E4942);
    out.insert(out.end(), p.bin.begin(), p.bin.end());
  }
  set_u32(out, 8, std::uint32_t(out.size()));
  return out;
}

// The triangle as a GLB: the buffer is the BIN chunk.
inline GlbParts triangle_glb() {
  json j = triangle_gltf();
  const auto bin = triangle_buffer();
  j["buffers"] = json::array({{{"byteLength", bin.size()}}});
  return {j.dump(), bin};
}

class HostileGltf : public ::testing::Test {
 protected:
  std::string error_of(const json& j, const std::string& name = "bad.gltf",
                       const ReadOptions& o = {}) {
    write_text(dir_ / name, j.dump());
    return error_of_file(dir_ / name, o);
  }
  std::string error_of_glb(const std::vector<std::uint8_t>& glb, const ReadOptions& o = {}) {
    write_bytes(dir_ / "bad.glb", glb);
    return error_of_file(dir_ / "bad.glb", o);
  }
  std::string error_of_file(const fs::path& file, const ReadOptions& o = {}) {
    const std::string e = read_error(file, o);
    EXPECT_ONE_LINE_ERROR(e, file);
    return e;
  }
  void expect_reads(const json& j, const std::string& name = "ok.gltf") {
    write_text(dir_ / name, j.dump());
    EXPECT_EQ(read_error(dir_ / name), "");
  }
  TempDir dir_;
};

}  // namespace curvify::reliability
