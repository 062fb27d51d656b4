// MTL materials, textures and the references to other files (material libraries, texture
// images) an OBJ or MTL file makes: how a reference is resolved and when it is refused, how
// MTL statements map to glTF metallic-roughness materials (the table is in obj_reader.h), and
// how texture images become glTF images, textures and samplers.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>

#include "io_internal.h"
#include "obj_reader.h"

namespace curvify {
namespace io::obj {

namespace {

// Reads a file that may be missing (nullopt); larger than max_bytes is an error.
std::optional<std::vector<std::uint8_t>> read_optional_file(const fs::path& file,
                                                            std::uint64_t max_bytes,
                                                            const std::string& what) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) return std::nullopt;
  return io::read_file(file, max_bytes, what);
}

void add_extension_used(tinygltf::Model& document, const std::string& name, bool required) {
  auto add = [&](std::vector<std::string>& list) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  add(document.extensionsUsed);
  if (required) add(document.extensionsRequired);
}

std::string normalized_reference(std::string_view written) {
  std::string path(trim(written));
  std::replace(path.begin(), path.end(), '\\', '/');
  while (path.size() > 2 && path[0] == '.' && path[1] == '/') path.erase(0, 2);
  return path;
}

// Statements whose value is a texture map (and may carry options).
bool is_map_keyword(std::string_view k) {
  return k.rfind("map_", 0) == 0 || k == "bump" || k == "norm" || k == "disp" || k == "decal" ||
         k == "refl";
}

// The MIME type of an image from its first bytes, else its extension; empty when unknown.
std::string image_mime_type(std::span<const std::uint8_t> bytes, const fs::path& file) {
  std::string sniffed = io::sniff_image_mime_type(bytes);
  if (!sniffed.empty()) return sniffed;
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (extension == ".png") return "image/png";
  if (extension == ".jpg" || extension == ".jpeg") return "image/jpeg";
  if (extension == ".webp") return "image/webp";
  if (extension == ".ktx2") return "image/ktx2";
  if (extension == ".tga") return "image/x-tga";
  return {};
}

// A statement kept in a material's extras: its numbers as a number or an array, anything else
// as the text written.
tinygltf::Value kept_value(std::string_view rest) {
  std::vector<double> values;
  std::string_view tokens = rest;
  bool numeric = true;
  for (std::string_view token = next_token(tokens); !token.empty(); token = next_token(tokens)) {
    double value = 0;
    numeric = numeric && parse_number(token, value) == NumberStatus::ok && std::isfinite(value);
    values.push_back(value);
  }
  if (numeric && values.size() == 1) return tinygltf::Value(values[0]);
  if (numeric && !values.empty()) {
    tinygltf::Value::Array array;
    for (const double v : values) array.emplace_back(v);
    return tinygltf::Value(std::move(array));
  }
  return tinygltf::Value(std::string(trim(rest)));
}

}  // namespace

// ---- references to other files -------------------------------------------------------------

// The file `written` refers to, relative to `folder`, or nullopt (with a warning naming
// `what`) when it is refused: a scheme, an absolute path or a path leaving the OBJ's folder
// without allow_external_uris.
std::optional<fs::path> ObjReader::resolve(const std::string& written, const fs::path& folder,
                                           const std::string& where, const std::string& what) {
  const std::string path = normalized_reference(written);
  if (path.empty()) {
    warn(where + ": " + what + " without a file name ignored");
    return std::nullopt;
  }
  const bool has_scheme = path.find("://") != std::string::npos || path.rfind("data:", 0) == 0;
  if (has_scheme) {
    warn(where + ": " + what + " is not a file path; skipped");
    return std::nullopt;
  }
  const bool drive_letter =
      path.size() >= 2 && path[1] == ':' && std::isalpha(static_cast<unsigned char>(path[0]));
  const fs::path relative(path);
  if (relative.is_absolute() || drive_letter) {
    if (!options_.allow_external_uris) {
      warn(where + ": " + what + " is an absolute path; skipped (external URIs are not allowed)");
      return std::nullopt;
    }
    return relative;
  }
  const fs::path full = (fs::absolute(folder) / relative).lexically_normal();
  if (!options_.allow_external_uris) {
    // Lexically inside, and still inside once symbolic links are followed.
    auto escapes = [](const fs::path& candidate, const fs::path& root) {
      const fs::path inside = candidate.lexically_relative(root);
      return inside.empty() || *inside.begin() == "..";
    };
    std::error_code error, root_error;
    const fs::path real = fs::weakly_canonical(full, error);
    const fs::path real_root = fs::weakly_canonical(root_, root_error);
    if (escapes(full, root_) || (!error && !root_error && escapes(real, real_root))) {
      warn(where + ": " + what +
           " is outside the OBJ's folder; skipped (external URIs are not allowed)");
      return std::nullopt;
    }
  }
  return full;
}

// ---- MTL ----------------------------------------------------------------------------------

void ObjReader::load_materials() {
  std::vector<MtlMaterial> materials;
  std::vector<fs::path> loaded;
  for (const auto& [written, line] : mtllibs_) {
    const std::string where = name_ + ": line " + std::to_string(line);
    // Several libraries per statement, separated by blanks; a single name with blanks too.
    std::vector<std::string> names;
    const fs::path whole = fs::path(file_).parent_path() / normalized_reference(written);
    std::error_code error;
    if (written.find_first_of(" \t") != std::string::npos && fs::is_regular_file(whole, error)) {
      names.push_back(written);
    } else {
      std::string_view rest = written;
      for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
        names.emplace_back(token);
      }
    }
    for (const std::string& mtl_written : names) {
      const std::optional<fs::path> mtl_file =
          resolve(mtl_written, root_, where, "material library " + in_quotes(mtl_written));
      if (!mtl_file) continue;
      if (std::find(loaded.begin(), loaded.end(), *mtl_file) != loaded.end()) continue;
      loaded.push_back(*mtl_file);
      const std::string mtl_name = mtl_file->filename().string();
      const std::optional<std::vector<std::uint8_t>> text =
          read_optional_file(*mtl_file, options_.max_bytes, mtl_name);
      if (!text) {
        warn(where + ": material library " + in_quotes(mtl_written) +
             " not found; its materials get default values");
        continue;
      }
      parse_mtl(std::string_view(reinterpret_cast<const char*>(text->data()), text->size()),
                *mtl_file, mtl_name, materials);
    }
  }

  for (const MtlMaterial& mtl : materials) {
    if (material_index_.count(mtl.name) != 0) {
      warn(mtl.where + ": material " + in_quotes(mtl.name) + " defined again; the first is used");
      continue;
    }
    material_index_[mtl.name] = make_material(mtl);
  }
  // Materials used but never defined: warned once each, default values.
  for (const PrimitiveBuilder& builder : primitives_) {
    if (builder.material.empty() || material_index_.count(builder.material) != 0) continue;
    warn(name_ + ": material " + in_quotes(builder.material) + " not found; using default values");
    MtlMaterial placeholder;
    placeholder.name = builder.material;
    material_index_[builder.material] = make_material(placeholder);
  }
}

void ObjReader::parse_mtl(std::string_view text, const fs::path& mtl_file,
                          const std::string& mtl_name, std::vector<MtlMaterial>& materials) {
  const fs::path folder = mtl_file.parent_path();
  std::map<std::string, std::pair<std::size_t, std::size_t>> unmapped;  // count, first line
  std::string_view all = text;
  std::size_t line_number = 0;
  MtlMaterial* current = nullptr;
  while (!all.empty()) {
    ++line_number;
    const std::size_t end = std::min(all.find('\n'), all.size());
    std::string_view rest = all.substr(0, end);
    all.remove_prefix(std::min(end + 1, all.size()));
    const std::string_view keyword = next_token(rest);
    if (keyword.empty() || keyword.front() == '#') continue;
    const std::string where = mtl_name + ": line " + std::to_string(line_number);
    if (keyword == "newmtl") {
      materials.emplace_back();
      current = &materials.back();
      current->name = std::string(trim(rest));
      current->where = where;
      continue;
    }
    if (current == nullptr) {
      warn(where + ": " + in_quotes(keyword) + " before any 'newmtl' ignored");
      continue;
    }
    if (map_mtl_statement(*current, keyword, rest, folder, where)) continue;
    // The map statements map_mtl_statement knows are always mapped: these have no glTF
    // equivalent, which is said once per keyword.
    if (is_map_keyword(keyword)) {
      auto& seen = unmapped[std::string(keyword)];
      if (seen.first++ == 0) seen.second = line_number;
    }
    current->extras[std::string(keyword)] = kept_value(rest);
  }
  for (const auto& [keyword, seen] : unmapped) {
    warn(mtl_name + ": line " + std::to_string(seen.second) + ": " + in_quotes(keyword) +
         " has no glTF equivalent; kept in material extras" +
         (seen.first > 1 ? " (" + std::to_string(seen.first) + " times)" : ""));
  }
}

// Sets the material property a statement maps to. False when the statement is kept in the
// material's extras instead (or as well, as for Ns): unknown, unmapped or with bad values.
// `rest` loses the options it has used (d's -halo), so that extras keep the value only.
bool ObjReader::map_mtl_statement(MtlMaterial& material, std::string_view keyword,
                                  std::string_view& rest, const fs::path& folder,
                                  const std::string& where) {
  auto colour = [&]() -> std::optional<std::array<double, 3>> {
    const auto values = mtl_numbers(keyword, rest, where, 1, 3);
    if (!values) return std::nullopt;
    const std::vector<double>& v = *values;
    return std::array<double, 3>{v[0], v.size() > 1 ? v[1] : v[0], v.size() > 2 ? v[2] : v[0]};
  };
  auto scalar = [&]() -> std::optional<double> {
    const auto values = mtl_numbers(keyword, rest, where, 1, 1);
    return values ? std::optional<double>((*values)[0]) : std::nullopt;
  };
  if (keyword == "Kd") {
    material.diffuse = colour();
    return material.diffuse.has_value();
  }
  if (keyword == "Ke") {
    material.emissive = colour();
    return material.emissive.has_value();
  }
  if (keyword == "d") {
    bool mapped = true;
    std::string_view tokens = rest;
    if (next_token(tokens) == "-halo") {
      rest = tokens;
      mapped = false;
    }
    material.dissolve = scalar();
    return mapped && material.dissolve.has_value();
  }
  if (keyword == "Tr") {
    material.transparency = scalar();
    return material.transparency.has_value();
  }
  if (keyword == "Ns") {
    material.shininess = scalar();
    return false;  // roughness is derived from it; the exponent is kept
  }
  if (keyword == "Pr") {
    material.roughness = scalar();
    return material.roughness.has_value();
  }
  if (keyword == "Pm") {
    material.metallic = scalar();
    return material.metallic.has_value();
  }
  if (keyword == "map_Kd") {
    material.diffuse_map = parse_texture(keyword, rest, folder, where);
  } else if (keyword == "map_Ke") {
    material.emissive_map = parse_texture(keyword, rest, folder, where);
  } else if (keyword == "norm") {
    material.normal_map = parse_texture(keyword, rest, folder, where);
  } else if (keyword == "map_Bump" || keyword == "map_bump" || keyword == "bump") {
    material.bump_map = parse_texture(keyword, rest, folder, where);
  } else {
    return false;
  }
  return true;
}

// The statement's values when they are min_count to max_count finite numbers; otherwise a
// warning and nullopt (the statement is then kept in extras).
std::optional<std::vector<double>> ObjReader::mtl_numbers(std::string_view keyword,
                                                          std::string_view rest,
                                                          const std::string& where,
                                                          std::size_t min_count,
                                                          std::size_t max_count) const {
  std::vector<double> values;
  std::string_view tokens = rest;
  for (std::string_view token = next_token(tokens); !token.empty(); token = next_token(tokens)) {
    double value = 0;
    if (parse_number(token, value) != NumberStatus::ok || !std::isfinite(value)) {
      values.clear();
      break;
    }
    values.push_back(value);
  }
  if (values.size() < min_count || values.size() > max_count) {
    warn(where + ": " + in_quotes(keyword) + " expects " + std::to_string(min_count) +
         (max_count > min_count ? " to " + std::to_string(max_count) : std::string()) +
         " numbers; kept in extras");
    return std::nullopt;
  }
  return values;
}

TextureRef ObjReader::parse_texture(std::string_view keyword, std::string_view rest,
                                    const fs::path& folder, const std::string& where) {
  TextureRef ref;
  ref.folder = folder;
  ref.where = where;
  // Options come first, each with a fixed number of arguments (-o, -s, -t: 1 to 3 numbers).
  static const std::map<std::string_view, int, std::less<>> argument_counts = {
      {"-blendu", 1},  {"-blendv", 1}, {"-boost", 1},  {"-mm", 2},    {"-o", 3},
      {"-s", 3},       {"-t", 3},      {"-texres", 1}, {"-clamp", 1}, {"-bm", 1},
      {"-imfchan", 1}, {"-type", 1},   {"-cc", 1}};
  for (;;) {
    std::string_view after = rest;
    const std::string_view option = next_token(after);
    const auto known = argument_counts.find(option);
    if (option.empty() || known == argument_counts.end()) break;
    rest = after;
    std::vector<double> values;
    std::string word;
    const bool vector_option = option == "-o" || option == "-s" || option == "-t";
    for (int k = 0; k < known->second; ++k) {
      std::string_view peek = rest;
      const std::string_view token = next_token(peek);
      double value = 0;
      const bool number = parse_number(token, value) == NumberStatus::ok;
      if (token.empty() || (vector_option && k > 0 && !number)) break;
      rest = peek;
      if (number)
        values.push_back(value);
      else
        word = std::string(token);
    }
    if ((option == "-o" || option == "-s") && !values.empty()) {
      std::array<double, 3>& target = option == "-o" ? ref.offset : ref.scale;
      for (std::size_t c = 0; c < values.size(); ++c) target[c] = values[c];
      ref.transformed = true;
    } else if (option == "-clamp" && (word == "on" || word == "off")) {
      ref.clamp = word == "on";
    } else if (option == "-bm" && values.size() == 1 &&
               (keyword == "map_Bump" || keyword == "map_bump" || keyword == "bump" ||
                keyword == "norm")) {
      ref.bump_multiplier = values[0];
    } else {
      warn(where + ": texture option " + std::string(option) + " of " + in_quotes(keyword) +
           " not supported; ignored");
    }
  }
  ref.path = normalized_reference(rest);
  return ref;
}

int ObjReader::make_material(const MtlMaterial& mtl) {
  tinygltf::Material material;
  material.name = mtl.name;
  const std::array<double, 3> diffuse = mtl.diffuse.value_or(std::array<double, 3>{1, 1, 1});
  double alpha = mtl.dissolve ? *mtl.dissolve : mtl.transparency ? 1.0 - *mtl.transparency : 1.0;
  alpha = std::clamp(alpha, 0.0, 1.0);
  auto unit = [](double v) { return std::clamp(v, 0.0, 1.0); };
  material.pbrMetallicRoughness.baseColorFactor = {unit(diffuse[0]), unit(diffuse[1]),
                                                   unit(diffuse[2]), alpha};
  if (alpha < 1) material.alphaMode = "BLEND";
  material.pbrMetallicRoughness.metallicFactor = unit(mtl.metallic.value_or(0.0));
  double roughness = 1.0;
  if (mtl.roughness) {
    roughness = *mtl.roughness;
  } else if (mtl.shininess) {
    roughness = std::sqrt(2.0 / (std::max(*mtl.shininess, 0.0) + 2.0));
  }
  material.pbrMetallicRoughness.roughnessFactor = unit(roughness);

  material.emissiveFactor = {0, 0, 0};
  if (mtl.emissive || mtl.emissive_map) {
    std::array<double, 3> emissive = mtl.emissive.value_or(std::array<double, 3>{1, 1, 1});
    const double strength = std::max({emissive[0], emissive[1], emissive[2]});
    if (strength > 1) {
      for (double& c : emissive) c /= strength;
      tinygltf::Value::Object extension;
      extension["emissiveStrength"] = tinygltf::Value(strength);
      material.extensions["KHR_materials_emissive_strength"] =
          tinygltf::Value(std::move(extension));
      add_extension_used(document_, "KHR_materials_emissive_strength", false);
    }
    material.emissiveFactor = {unit(emissive[0]), unit(emissive[1]), unit(emissive[2])};
  }

  if (mtl.diffuse_map)
    set_texture(*mtl.diffuse_map, mtl.name, material.pbrMetallicRoughness.baseColorTexture);
  if (mtl.emissive_map) set_texture(*mtl.emissive_map, mtl.name, material.emissiveTexture);
  const std::optional<TextureRef>& normal = mtl.normal_map ? mtl.normal_map : mtl.bump_map;
  if (normal) {
    tinygltf::TextureInfo info;
    set_texture(*normal, mtl.name, info);
    if (info.index >= 0) {
      material.normalTexture.index = info.index;
      material.normalTexture.extensions = std::move(info.extensions);
      if (normal->bump_multiplier) material.normalTexture.scale = *normal->bump_multiplier;
    }
  }
  if (!mtl.extras.empty()) {
    tinygltf::Value::Object extras;
    extras["mtl"] = tinygltf::Value(mtl.extras);
    material.extras = tinygltf::Value(std::move(extras));
  }
  document_.materials.push_back(std::move(material));
  return int(document_.materials.size() - 1);
}

void ObjReader::set_texture(const TextureRef& ref, const std::string& material,
                            tinygltf::TextureInfo& info) {
  info.index = texture_index(ref, material);
  if (info.index < 0 || !ref.transformed) return;
  // OBJ maps (u, v) to (s_u u + o_u, s_v v + o_v) with v up; in glTF's flipped v' = 1 - v:
  // v'' = 1 - (s_v (1 - v') + o_v) = s_v v' + (1 - s_v - o_v).
  tinygltf::Value::Object transform;
  transform["offset"] = tinygltf::Value(tinygltf::Value::Array{
      tinygltf::Value(ref.offset[0]), tinygltf::Value(1.0 - ref.scale[1] - ref.offset[1])});
  transform["scale"] = tinygltf::Value(
      tinygltf::Value::Array{tinygltf::Value(ref.scale[0]), tinygltf::Value(ref.scale[1])});
  info.extensions["KHR_texture_transform"] = tinygltf::Value(std::move(transform));
  add_extension_used(document_, "KHR_texture_transform", false);
}

int ObjReader::texture_index(const TextureRef& ref, const std::string& material) {
  const std::string what = "texture " + in_quotes(ref.path) + " of material " + in_quotes(material);
  const std::optional<fs::path> file = resolve(ref.path, ref.folder, ref.where, what);
  if (!file) return -1;
  const std::string key = file->string();
  int image = -1;
  if (const auto it = image_index_.find(key); it != image_index_.end()) {
    image = it->second;
  } else {
    image_index_[key] = -1;  // warn only once per file
    std::optional<std::vector<std::uint8_t>> bytes = read_optional_file(
        *file, options_.max_bytes, ref.where + ": texture " + in_quotes(ref.path));
    if (!bytes) {
      warn(ref.where + ": texture " + in_quotes(ref.path) + " of material " + in_quotes(material) +
           " not found; texture omitted");
      return -1;
    }
    const std::string mime_type = image_mime_type(*bytes, *file);
    if (mime_type != "image/png" && mime_type != "image/jpeg" && mime_type != "image/webp" &&
        mime_type != "image/ktx2") {
      warn(ref.where + ": texture " + in_quotes(ref.path) + " is not PNG, JPEG, WebP or KTX2 (" +
           (mime_type.empty() ? std::string("unknown format") : mime_type) +
           "), which glTF cannot reference; texture omitted");
      return -1;
    }
    tinygltf::Image gltf_image;
    gltf_image.name = file->stem().string();
    gltf_image.mimeType = mime_type;
    // The path as written (relative to the OBJ's folder when inside it) for writers to copy.
    const fs::path inside = file->lexically_relative(root_);
    gltf_image.uri =
        !inside.empty() && *inside.begin() != ".." ? inside.generic_string() : ref.path;
    gltf_image.image = std::move(*bytes);
    document_.images.push_back(std::move(gltf_image));
    image = int(document_.images.size() - 1);
    image_index_[key] = image;
  }
  if (image < 0) return -1;

  const auto [it, inserted] = texture_index_.try_emplace({image, ref.clamp}, -1);
  if (!inserted) return it->second;
  tinygltf::Texture texture;
  const std::string& mime_type = document_.images[std::size_t(image)].mimeType;
  if (mime_type == "image/webp" || mime_type == "image/ktx2") {
    const std::string extension =
        mime_type == "image/webp" ? "EXT_texture_webp" : "KHR_texture_basisu";
    tinygltf::Value::Object source;
    source["source"] = tinygltf::Value(image);
    texture.extensions[extension] = tinygltf::Value(std::move(source));
    add_extension_used(document_, extension, true);
  } else {
    texture.source = image;
  }
  if (ref.clamp) {
    if (clamp_sampler_ < 0) {
      tinygltf::Sampler sampler;
      sampler.name = "clamp";
      sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
      sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
      document_.samplers.push_back(sampler);
      clamp_sampler_ = int(document_.samplers.size() - 1);
    }
    texture.sampler = clamp_sampler_;
  }
  document_.textures.push_back(std::move(texture));
  it->second = int(document_.textures.size() - 1);
  return it->second;
}

}  // namespace io::obj
}  // namespace curvify
