// Meshes, one placed unit at a time (meshes/unit_converter.h): every unit prepared in order,
// refined in parallel, finished in order; the accessors the units added then stand in the order
// of a run that converts each unit alone.
#include <algorithm>
#include <memory>
#include <set>

#include "curvify/parallel.h"
#include "meshes/unit_converter.h"

namespace curvify::convert_detail {

namespace {

// The accessors that units added, in the order of a run that finishes each unit before it
// prepares the next: the prepare phase of every unit comes first in convert_meshes, so its
// additions are moved behind those of the units before it (the same file for every thread
// count, and the same as when each unit ran alone).
struct AddedRange {
  std::size_t unit, begin, end;
};

void order_accessors_by_unit(Converter& c, std::size_t first, std::vector<AddedRange> ranges) {
  std::stable_sort(ranges.begin(), ranges.end(),
                   [](const AddedRange& a, const AddedRange& b) { return a.unit < b.unit; });
  const std::size_t total = c.doc.accessors.size();
  std::vector<int> remap(total);
  for (std::size_t i = 0; i < total; ++i) remap[i] = int(i);
  std::size_t next = first;
  bool moved = false;
  for (const AddedRange& r : ranges)
    for (std::size_t i = r.begin; i < r.end; ++i) moved |= next != i, remap[i] = int(next++);
  if (!moved) return;
  std::vector<tinygltf::Accessor> accessors(total - first);
  std::vector<AccessorData> data(total - first);
  for (std::size_t i = first; i < total; ++i) {
    accessors[remap[i] - first] = std::move(c.doc.accessors[i]);
    data[remap[i] - first] = std::move(c.scene.data[i]);
  }
  for (std::size_t i = first; i < total; ++i) {
    c.doc.accessors[i] = std::move(accessors[i - first]);
    c.scene.data[i] = std::move(data[i - first]);
  }
  auto map = [&](int acc) { return acc >= 0 && std::size_t(acc) < total ? remap[acc] : acc; };
  for_each_accessor_reference(c.doc, [&](int& acc) { acc = map(acc); });
  std::set<int> replaced;
  for (const int acc : c.replaced) replaced.insert(map(acc));
  c.replaced = std::move(replaced);
  for (auto& [key, ported] : c.ported) {
    ported.position4d = map(ported.position4d);
    ported.normal4d = map(ported.normal4d);
    ported.tangent4d = map(ported.tangent4d);
  }
  std::set<std::pair<int, int>> measured;
  for (const auto& [acc, node] : c.measured) measured.insert({map(acc), node});
  c.measured = std::move(measured);
}

}  // namespace

void convert_meshes(Converter& c) {
  const std::size_t first = c.doc.accessors.size();
  std::vector<AddedRange> added;
  std::vector<std::unique_ptr<UnitConverter>> units;
  for (std::size_t k = 0; k < c.units.size(); ++k) {
    const std::size_t begin = c.doc.accessors.size();
    units.push_back(std::make_unique<UnitConverter>(c, c.units[k]));
    units.back()->prepare();
    added.push_back({k, begin, c.doc.accessors.size()});
  }
  // Each unit's cap as if the others kept their input counts; finish checks the sum in order.
  const std::size_t reserved = c.committed_triangles + c.pending_triangles;
  parallel_for(c.options.threads, units.size(), [&](std::size_t k) {
    const std::size_t others = reserved - units[k]->triangles_in();
    units[k]->refine(c.options.max_triangles > others ? c.options.max_triangles - others : 0);
  });
  for (std::size_t k = 0; k < units.size(); ++k) {
    const std::size_t begin = c.doc.accessors.size();
    units[k]->finish();
    added.push_back({k, begin, c.doc.accessors.size()});
  }
  order_accessors_by_unit(c, first, std::move(added));
}

}  // namespace curvify::convert_detail
