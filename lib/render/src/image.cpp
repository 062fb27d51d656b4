// Stage 5: images out, through OpenImageIO, chosen by the file's extension. Frames are linear
// and premultiplied; 8-bit formats get the sRGB curve and straight alpha.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "curvify/render.h"

namespace curvify {

namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

unsigned char srgb8(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::lround(s * 255));
}

bool has_transparency(const Image& image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4)
    if (image.rgba[i] < 1) return true;
  return false;
}

// 8-bit sRGB pixels with straight alpha, `channels` 3 or 4.
std::vector<unsigned char> to_srgb8(const Image& image, int channels) {
  const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
  std::vector<unsigned char> out(n * std::size_t(channels));
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &image.rgba[i * 4];
    const float a = p[3];
    const float un = channels == 4 && a > 0 && a < 1 ? 1 / a : 1;  // un-premultiply
    for (int c = 0; c < 3; ++c) out[i * std::size_t(channels) + std::size_t(c)] = srgb8(p[c] * un);
    if (channels == 4)
      out[i * 4 + 3] = static_cast<unsigned char>(std::lround(std::clamp(a, 0.0f, 1.0f) * 255));
  }
  return out;
}

// A temporary name beside `file`, keeping its extension (OpenImageIO picks the format by it).
fs::path temporary_beside(const fs::path& file) {
  std::random_device random;
  return file.parent_path() / ("." + file.stem().string() + ".tmp" +
                               std::to_string(random() % 1000000) + file.extension().string());
}

// Opens `temp`, lets `write` fill it, closes, renames over `file`; cleans up on any failure.
template <class Write>
void write_atomically(const fs::path& file, const OIIO::ImageSpec& spec, int subimages,
                      const std::vector<OIIO::ImageSpec>& specs, Write write) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(file.string() + ": cannot write: folder " + dir.string() + " does not exist");
  const fs::path temp = temporary_beside(file);
  auto out = OIIO::ImageOutput::create(temp.string());
  if (!out) throw Error(file.string() + ": cannot write: " + OIIO::geterror());
  const bool opened = subimages > 1 ? out->open(temp.string(), subimages, specs.data())
                                    : out->open(temp.string(), spec);
  if (!opened) {
    const std::string why = out->geterror();
    fs::remove(temp, ec);
    throw Error(file.string() + ": cannot write: " + why);
  }
  const bool ok = write(*out, temp.string());
  const std::string why = out->geterror();
  const bool closed = out->close();
  if (!ok || !closed) {
    fs::remove(temp, ec);
    throw Error(file.string() + ": cannot write: " + (why.empty() ? out->geterror() : why));
  }
  fs::rename(temp, file, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw Error(file.string() + ": cannot write: " + ec.message());
  }
}

}  // namespace

void write_image(const Image& image, const fs::path& file) {
  const std::string ext = lower_extension(file);
  if (image.width <= 0 || image.height <= 0) throw Error(file.string() + ": empty image");
  if (ext == ".exr") {
    const bool z = !image.depth.empty();
    OIIO::ImageSpec spec(image.width, image.height, z ? 5 : 4, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    if (z) {
      spec.channelnames.push_back("Z");
      spec.z_channel = 4;
    }
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    std::vector<float> pixels;
    const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
    if (z) {
      pixels.resize(n * 5);
      for (std::size_t i = 0; i < n; ++i) {
        std::copy_n(&image.rgba[i * 4], 4, &pixels[i * 5]);
        pixels[i * 5 + 4] = image.depth[i];
      }
    }
    write_atomically(file, spec, 1, {}, [&](OIIO::ImageOutput& out, const std::string&) {
      return out.write_image(OIIO::TypeDesc::FLOAT, z ? pixels.data() : image.rgba.data());
    });
    return;
  }
  const bool png = ext == ".png", jpeg = ext == ".jpg" || ext == ".jpeg", gif = ext == ".gif";
  if (!png && !jpeg && !gif)
    throw Error(file.string() + ": unknown image type '" + ext +
                "' (use .png, .jpg, .exr or .gif)");
  if (gif) {
    write_gif(std::span<const Image>(&image, 1), file, 10);
    return;
  }
  const int channels = png && has_transparency(image) ? 4 : 3;
  OIIO::ImageSpec spec(image.width, image.height, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (jpeg) spec.attribute("CompressionQuality", 92);
  const std::vector<unsigned char> pixels = to_srgb8(image, channels);
  write_atomically(file, spec, 1, {}, [&](OIIO::ImageOutput& out, const std::string&) {
    return out.write_image(OIIO::TypeDesc::UINT8, pixels.data());
  });
}

void write_gif(std::span<const Image> frames, const fs::path& file, double fps) {
  if (frames.empty()) throw Error(file.string() + ": no frames to write");
  OIIO::ImageSpec spec(frames[0].width, frames[0].height, 4, OIIO::TypeDesc::UINT8);
  const int rate[2] = {int(std::lround(fps * 100)), 100};
  spec.attribute("FramesPerSecond", OIIO::TypeRational, rate);
  spec.attribute("oiio:LoopCount", 0);
  spec.attribute("oiio:ColorSpace", "sRGB");
  std::vector<OIIO::ImageSpec> specs(frames.size(), spec);
  write_atomically(file, spec, int(frames.size()), specs,
                   [&](OIIO::ImageOutput& out, const std::string& name) {
                     for (std::size_t i = 0; i < frames.size(); ++i) {
                       if (frames[i].width != spec.width || frames[i].height != spec.height)
                         return false;
                       if (i > 0 && !out.open(name, specs[i], OIIO::ImageOutput::AppendSubimage))
                         return false;
                       const std::vector<unsigned char> pixels = to_srgb8(frames[i], 4);
                       if (!out.write_image(OIIO::TypeDesc::UINT8, pixels.data())) return false;
                     }
                     return true;
                   });
}

Image compose_grid(std::span<const Image> images, std::span<const std::string> labels, int columns,
                   const WarningSink& warn) {
  if (images.empty()) return {};
  const int w = images[0].width, h = images[0].height;
  columns = std::clamp(columns, 1, int(images.size()));
  const int rows = (int(images.size()) + columns - 1) / columns;
  Image grid;
  grid.width = w * columns;
  grid.height = h * rows;
  grid.rgba.assign(std::size_t(grid.width) * std::size_t(grid.height) * 4, 0.0f);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Image& im = images[i];
    if (im.width != w || im.height != h) throw Error("compose_grid: images differ in size");
    const int ox = int(i) % columns * w, oy = int(i) / columns * h;
    for (int y = 0; y < h; ++y)
      std::copy_n(&im.rgba[std::size_t(y) * std::size_t(w) * 4], std::size_t(w) * 4,
                  &grid.rgba[((std::size_t(oy) + std::size_t(y)) * std::size_t(grid.width) +
                              std::size_t(ox)) *
                             4]);
  }
  const char* fonts[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                         "/usr/share/fonts/TTF/DejaVuSans.ttf",
                         "/usr/share/fonts/dejavu/DejaVuSans.ttf"};
  std::string font;
  for (const char* f : fonts) {
    std::error_code ec;
    if (fs::exists(f, ec)) {
      font = f;
      break;
    }
  }
  if (font.empty()) {
    if (warn && !labels.empty()) warn("no DejaVu Sans font found; grid labels left out");
    return grid;
  }
  OIIO::ImageBuf buf(OIIO::ImageSpec(grid.width, grid.height, 4, OIIO::TypeDesc::FLOAT),
                     grid.rgba.data());
  const int size = std::max(12, h / 14);
  const float white[4] = {1, 1, 1, 1};
  for (std::size_t i = 0; i < images.size() && i < labels.size(); ++i) {
    const int ox = int(i) % columns * w, oy = int(i) / columns * h;
    if (!OIIO::ImageBufAlgo::render_text(buf, ox + size / 2, oy + size * 3 / 2, labels[i], size,
                                         font, white, OIIO::ImageBufAlgo::TextAlignX::Left,
                                         OIIO::ImageBufAlgo::TextAlignY::Baseline, 1)) {
      if (warn) warn("grid label '" + labels[i] + "' not drawn: " + buf.geterror());
      break;
    }
  }
  return grid;
}

}  // namespace curvify
