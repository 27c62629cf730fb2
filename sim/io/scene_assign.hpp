// The first stage of loading: a scene file, a sweep variant's values and the --set
// overrides become one flat list of assignments "dotted.key = node", each with where its
// key and value are written; unknown and duplicated keys are reported here, with
// did-you-mean.  Then the loader (scene.cpp) and its declaration, load().
//
// Private to sim/io.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "sim/io/scene.hpp"
#include "sim/io/scene_yaml.hpp"

namespace magbeads::sim::scene_detail {

/// Adds the assignments of the scene file in text (L.name names it).
void collect_file(Loader& L, const std::string& text, std::vector<Assign>& assigns);
/// Reports a key given twice in the file in different forms (cell: {h:} and cell.h:).
void report_duplicate_forms(Loader& L, const std::vector<Assign>& assigns);
/// A sweep variant: its values count as the file's; a swept key (any form of the field)
/// must not also be given outside sweep:.
void add_swept_values(Loader& L, const std::vector<Assign>& sweep, std::vector<Assign>& assigns);

/// An override of one field of one view, output.views[index].field, applied once the views are read.
struct ViewOverride {
  std::size_t index;
  std::string field;
  Assign a;
};

/// Adds the --set overrides, which replace what the file says ("key=value", a section's
/// map, or one field of one view).
void collect_overrides(Loader& L, const std::vector<std::string>& overrides, std::vector<Assign>& assigns,
                       std::vector<ViewOverride>& view_overrides);
/// Final value of each key: the last assignment wins; an override of any form of the
/// field replaces every form the file gave.  The first n_file assignments are the file's.
std::map<std::string, const Assign*> final_values(const std::vector<Assign>& assigns, std::size_t n_file);

/// Loads a scene from text (scene.cpp); sweep: the swept values of one variant of a sweep
/// (load_sweep()), or null for a plain scene, which must not have a sweep: section.
/// Throws SceneError with every problem.
Params load(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
            const std::vector<Assign>* sweep = nullptr, const LoadOptions& opt = {});

}  // namespace magbeads::sim::scene_detail
