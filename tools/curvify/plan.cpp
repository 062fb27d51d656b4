// The curvify tool's batch plan (batch.h): inputs expanded into jobs, outputs mapped, collisions
// refused, the shard taken.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "batch.h"

namespace curvify::tool {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

bool is_input_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return ext == ".gltf" || ext == ".glb" || ext == ".obj";
}

fs::path normal(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

fs::path common_ancestor(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) return {};
  fs::path common = dirs.front();
  for (const fs::path& d : dirs) {
    fs::path next;
    auto a = common.begin(), b = d.begin();
    for (; a != common.end() && b != d.end() && *a == *b; ++a, ++b) next /= *a;
    common = next;
  }
  return common;
}

// The files a job writes: the output, and for .gltf its <stem>.bin; its images are
// <stem>_<digits>.<ext> (the glTF writer's names, docs/io.md), which no other output of the
// run can take (an image extension is never .bin, .gltf or .glb).
bool is_image_of(const fs::path& file, const fs::path& gltf_output) {
  if (file.parent_path() != gltf_output.parent_path()) return false;
  const std::string name = lower(file.filename().string());
  const std::string prefix = lower(gltf_output.stem().string()) + "_";
  if (name.rfind(prefix, 0) != 0) return false;
  std::size_t i = prefix.size();
  const std::size_t digits = i;
  while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
  return i > digits && i < name.size() && name[i] == '.';
}

// Refuses (job.error) every job that would write over a file the run reads: an input, or a
// file an input reads (its .bin, images, .mtl, textures: curvify::referenced_files). Only the
// inputs in a folder that receives an output, or above one, are opened for that.
void refuse_collisions(std::vector<Job>& jobs) {
  std::set<fs::path> output_dirs;
  for (const Job& j : jobs) output_dirs.insert(normal(j.output).parent_path());
  auto near_outputs = [&](const fs::path& dir) {
    for (const fs::path& out : output_dirs) {
      const fs::path rel = out.lexically_relative(dir);
      if (!rel.empty() && *rel.begin() != "..") return true;
    }
    return false;
  };
  std::map<fs::path, fs::path> read;  // file the run reads -> the input that reads it
  for (const Job& j : jobs) read.emplace(normal(j.input), normal(j.input));
  for (const Job& j : jobs) {
    const fs::path input = normal(j.input);
    if (!near_outputs(input.parent_path())) continue;
    for (const fs::path& f : referenced_files(input)) read.emplace(normal(f), input);
  }
  auto collision = [&](const fs::path& written) -> std::string {
    const auto it = read.find(written);
    if (it == read.end()) return {};
    return it->first == it->second
               ? "it is an input"
               : "it is a file that the input " + it->second.string() + " reads";
  };
  for (Job& j : jobs) {
    if (!j.error.empty()) continue;
    const fs::path out = normal(j.output);
    std::vector<fs::path> written = {out};
    const bool gltf = lower(out.extension().string()) == ".gltf";
    if (gltf) written.push_back(out.parent_path() / (out.stem().string() + ".bin"));
    for (const fs::path& w : written)
      if (const std::string why = collision(w); !why.empty()) {
        j.error = j.input.string() + ": refusing to write " + w.string() + ": " + why;
        break;
      }
    if (!j.error.empty() || !gltf) continue;
    for (const auto& [file, input] : read)
      if (is_image_of(file, out)) {
        j.error = j.input.string() + ": refusing to write " + out.string() +
                  ": its images take names like " + file.filename().string() + ", " +
                  collision(file) + "; choose another output name";
        break;
      }
  }
}

}  // namespace

std::vector<Job> plan_jobs(const BatchOptions& o) {
  if (o.inputs.empty()) throw UsageError("no inputs (give files or folders, or --inputs-from)");
  if (o.output.empty()) throw UsageError("-o OUTPUT is required");
  std::error_code ec;
  const bool output_is_dir = fs::is_directory(o.output, ec);
  const std::string out_string = o.output.string();
  const bool output_looks_dir = !out_string.empty() && (out_string.back() == '/');
  std::vector<Job> jobs;
  const bool single = o.inputs.size() == 1 && !fs::is_directory(o.inputs[0], ec) &&
                      !output_is_dir && !output_looks_dir;
  if (single) {
    const std::string ext = lower(o.output.extension().string());
    if (ext != ".glb" && ext != ".gltf")
      throw UsageError("-o " + out_string +
                       ": for one input OUTPUT is a .glb or .gltf file (or an existing folder)");
    if (o.format && "." + *o.format != ext)
      throw UsageError("--format " + *o.format + " contradicts -o " + out_string);
    jobs.push_back({o.inputs[0], o.output, {}});
  } else {
    const std::string out_ext = lower(o.output.extension().string());
    if ((fs::exists(o.output, ec) && !output_is_dir) ||
        (!output_is_dir && (out_ext == ".glb" || out_ext == ".gltf")))
      throw UsageError("-o " + out_string +
                       ": with several inputs or a folder, OUTPUT must be a folder");
    const std::string ext = "." + o.format.value_or("glb");
    const fs::path out_abs = normal(o.output);
    std::vector<fs::path> files, bases;
    std::set<fs::path> seen;
    for (const fs::path& in : o.inputs) {
      const fs::path abs = normal(in);
      if (fs::is_directory(in, ec)) {
        bases.push_back(o.inputs.size() == 1 ? abs : abs.parent_path());
        std::vector<fs::path> found;
        for (auto it = fs::recursive_directory_iterator(
                 in, fs::directory_options::skip_permission_denied, ec);
             it != fs::recursive_directory_iterator(); it.increment(ec)) {
          if (ec) break;
          const fs::path p = normal(it->path());
          if (it->is_directory(ec) && p == out_abs) {
            it.disable_recursion_pending();  // never convert our own outputs again
            continue;
          }
          if (it->is_regular_file(ec) && is_input_file(p)) found.push_back(p);
        }
        std::sort(found.begin(), found.end());
        for (const fs::path& p : found)
          if (seen.insert(p).second) files.push_back(p);
      } else {
        bases.push_back(abs.parent_path());
        if (seen.insert(abs).second) files.push_back(abs);
      }
    }
    if (files.empty()) throw UsageError("no .gltf, .glb or .obj files in the inputs");
    const fs::path base = common_ancestor(bases);
    std::map<fs::path, fs::path> produced;  // output -> input
    for (const fs::path& f : files) {
      fs::path rel = f.lexically_relative(base);
      if (rel.empty() || *rel.begin() == "..") rel = f.filename();
      Job job{f, o.output / rel.replace_extension(ext), {}};
      const auto [it, fresh] = produced.emplace(normal(job.output), f);
      if (!fresh)
        job.error = f.string() + ": its output " + job.output.string() + " is also the output of " +
                    it->second.string() + "; convert it separately";
      jobs.push_back(std::move(job));
    }
  }
  refuse_collisions(jobs);
  // Shard: every N-th job of the full, ordered list.
  std::vector<Job> mine;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (i % o.shard_count == o.shard_index) mine.push_back(std::move(jobs[i]));
  return mine;
}

}  // namespace curvify::tool
