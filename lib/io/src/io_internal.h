// The io module's internal table of contents: what the reader, the writer and their helpers
// share. Nothing here is public API.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "curvify/io.h"
#include "curvify/json_value.h"

namespace curvify::io {

// ---- files (atomic_file.cpp) ----------------------------------------------------------------

// Reads a whole regular file, refusing directories, missing files and files larger than
// max_bytes. `what` names the file in messages.
std::vector<std::uint8_t> read_file(const std::filesystem::path& file, std::uint64_t max_bytes,
                                    const std::string& what);
// A whole regular file mapped read-only (no copy; pages come from the page cache), with the
// same refusals as read_file. Empty files map to an empty span.
class MappedFile {
 public:
  // How the caller will read the bytes: a parser that reads a text front to back (OBJ) says
  // so, and the kernel reads ahead further and drops pages behind it sooner (MADV_SEQUENTIAL);
  // a glTF buffer is read where its accessors point.
  enum class Access { as_needed, sequential };

  MappedFile() = default;
  MappedFile(const std::filesystem::path& file, std::uint64_t max_bytes, const std::string& what,
             Access access = Access::as_needed);
  ~MappedFile();
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }
  std::string_view text() const {
    return data_ == nullptr ? std::string_view()
                            : std::string_view(reinterpret_cast<const char*>(data_), size_);
  }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

// Reads `length` bytes at `offset` of an open file into `out`.
void read_exact(int fd, std::uint64_t offset, std::uint8_t* out, std::size_t length,
                const std::string& what);

// A file written under a temporary name in the target's folder and renamed over the target
// on commit(); destroyed without commit() it removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::span<const std::uint8_t> bytes);
  void write(std::string_view text) {
    write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  }
  void write_zeros(std::size_t n);
  // fsync, rename over the target, fsync the folder.
  void commit();

 private:
  void flush();

  std::filesystem::path target_;
  std::filesystem::path temp_;
  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;  // small writes are gathered here
};

// ---- URIs (uri.cpp) -------------------------------------------------------------------------

bool is_data_uri(std::string_view uri);
// Decodes "data:[<mediatype>][;base64],<data>"; sets mime_type (may be empty).
std::vector<std::uint8_t> decode_data_uri(std::string_view uri, std::string& mime_type,
                                          const std::string& where);
// Resolves a relative URI reference against `folder`: percent-decoded, '\' taken as '/',
// and refused when it is absolute, has a scheme, or escapes the folder (also through a
// symbolic link), unless allow_external (then absolute paths, `..` and file: URIs pass).
std::filesystem::path resolve_uri(std::string_view uri, const std::filesystem::path& folder,
                                  bool allow_external, const std::string& where);
// Percent-encodes a file name for a uri (keeps unreserved ASCII, and UTF-8 when the whole name
// is UTF-8).
std::string encode_uri_file_name(std::string_view name);
// Guesses an image's MIME type from its first bytes ("" when unknown).
std::string sniff_image_mime_type(std::span<const std::uint8_t> bytes);
// "png", "jpg", ... for a MIME type ("bin" when unknown).
std::string extension_for_mime_type(std::string_view mime_type);

// ---- JSON values (json_value.cpp; value_to_json is curvify/json_value.h)
// -----------------------------------------------------------

// Like tinygltf's own parser: nulls and empty containers dropped, integers as int.
tinygltf::Value json_to_value(const nlohmann::json& json);

// Sets out["extras"] and out["extensions"] from the document's values, reusing the text
// that was read (kept by tinygltf's StoreOriginalJSON option) wherever the value has not
// changed since, so that unknown extensions and extras come out verbatim: nulls, empty
// objects and 64-bit integers that tinygltf::Value cannot hold included.
void put_extras_and_extensions(nlohmann::json& out, const tinygltf::Value& extras,
                               const std::string& extras_json,
                               const tinygltf::ExtensionMap& extensions,
                               const std::string& extensions_json);

// glTF's JSON is UTF-8, OBJ and MTL files and file names need not be: returns `text` when it
// is valid UTF-8, else `text` read as Latin-1 (every byte one character, so nothing is lost)
// and encoded as UTF-8.
std::string to_utf8(std::string_view text);
// `text` for a one-line message: control characters (newlines in a JSON string, ...) become
// \xNN escapes and it is cut after `max_length` bytes.
std::string printable(std::string_view text, std::size_t max_length = 200);

// ---- Draco (draco_codec.cpp) ----------------------------------------------------------------

// Decodes the KHR_draco_mesh_compression data of one primitive into scene.data: the
// attributes named by the extension and the indices (created when the primitive had none).
// Accessor counts follow the decoded data. `where` names the primitive.
void decode_draco_primitive(Scene& scene, tinygltf::Primitive& primitive,
                            std::span<const std::uint8_t> compressed, const ReadOptions& options,
                            std::uint64_t& decoded_bytes, const std::string& where);

// The counts a Draco bitstream declares before its data (draco_header.cpp): faces (0 for a
// point cloud) and points (for Edgebreaker, the position vertices: attribute seams add
// points later). nullopt when the header cannot be read; libdraco then refuses it too.
struct DracoCounts {
  bool mesh = false;
  std::uint64_t faces = 0;
  std::uint64_t points = 0;
};
std::optional<DracoCounts> read_draco_counts(std::span<const std::uint8_t> data);

struct DracoAttributeInput {
  std::string name;          // POSITION, NORMAL, TEXCOORD_0, ..., _CUSTOM
  const AccessorData* data;  // the vertex data
};
struct DracoEncoded {
  std::vector<std::uint8_t> bytes;    // the compressed bufferView
  std::vector<int> attribute_ids;     // Draco unique id per input attribute
  std::vector<AccessorData> decoded;  // what a decoder gets back, per input attribute
  std::size_t decoded_index_count = 0;
  std::uint32_t decoded_min_index = 0;
  std::uint32_t decoded_max_index = 0;
};
// Compresses one triangle primitive. Returns false (with a warning) where Draco cannot
// represent it.
bool encode_draco_primitive(std::span<const DracoAttributeInput> attributes,
                            std::span<const std::uint32_t> indices, const DracoOptions& options,
                            DracoEncoded& out, const WriteOptions& write_options,
                            const std::string& where);

// ---- small helpers --------------------------------------------------------------------------

inline std::string index_name(std::string_view kind, std::size_t i) {
  return std::string(kind) + "[" + std::to_string(i) + "]";
}

// a * b + c with overflow detection; false when the result does not fit in 64 bits.
inline bool mul_add(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t& out) {
  std::uint64_t product;
  if (__builtin_mul_overflow(a, b, &product)) return false;
  return !__builtin_add_overflow(product, c, &out);
}

// Size of one element in a buffer: matrices of 1- and 2-byte components pad each column to
// 4 bytes (glTF 2.0, 3.6.2.4 "Data Alignment").
std::size_t buffer_element_size(int type, int component_type);
// Copies `count` elements laid out as in a buffer (stride apart, column-padded matrices)
// into tightly packed ones, and back.
void unpack_elements(const std::uint8_t* src, std::size_t stride, std::size_t count, int type,
                     int component_type, std::uint8_t* dst);
void pack_elements(const std::uint8_t* src, std::size_t count, int type, int component_type,
                   std::size_t stride, std::uint8_t* dst);

}  // namespace curvify::io
