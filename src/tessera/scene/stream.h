// Streaming of scene graphs to and from the binary .tsc format — seed 002 §7 "Streaming of
// scene graphs" (register / save / load / link with unique ids, factories by type tag,
// post-link semantics, top-level objects, byte order) and seed 000 "Scene graphs".
//
// The seed's design, with stable ids instead of old pointers:
//  - Register: one pre-order traversal from the root collects the unique objects — nodes,
//    then the meshes, materials and textures they reach (a geometry node's mesh and material,
//    a material's texture, attached material/texture states) and their render-state
//    attachments and controllers. An object gets the id = its position in its section in
//    first-reach order, so shared resources are written once and ids do not depend on handle
//    values, addition order or memory addresses. Resources no node reaches are not written.
//  - Save: every object writes a type tag (node kind, controller type), its native data and
//    the ids of the objects it refers to. Derived data (world transforms, bounds, effective
//    states, the LOD choice) is not written.
//  - Load: each section is parsed by the factory for its records' type tags into link records
//    (native data + unresolved ids); every id is range-checked against its section.
//  - Link: ids become handles/NodeIds while the Scene is built, sections in dependency order
//    (textures → materials, meshes → nodes → states and controllers, whose light lists and
//    nodes refer back to nodes). Linking one object never reads another object's state.
//  - Post-link: only what needs the whole hierarchy (a switch's active child, which needs its
//    children) runs after all nodes exist. loadScene does NOT call Scene::update(): the caller
//    does, as after building a scene by hand.
//  - Top-level objects: a section lists them (type tag + id), the sentinel the seed asks for.
//    Version 1 holds exactly one: the root node.
//
// File layout (docs/scene-format.md has every record): the container of
// detail/tsc_container.h (magic "TSC\0", version, flags, section table with a CRC-32 per
// section) and the sections strings, textures, meshes, materials, render_states, controllers,
// nodes, top_level. Everything little-endian, written value by value; floats by their bits.
//
// Determinism: save(load(save(s))) == save(s) byte for byte, and save(load(b)) is canonical:
// load accepts only files whose re-save would give the same bytes (the fuzzer checks this).
//
// Errors: every failure names the file, the section (or "header") and the file byte offset:
//   "x.tsc: section 'nodes' at byte 1234: node 5: parent index 77 out of range (node 5 is in
//   pre-order, so its parent must be one of nodes 0..4)".
// No count is trusted: before allocating for n records the loader checks that the section's
// remaining bytes can hold n records of their minimum size. saveScene fails only for a
// controller type it cannot write (its name in the message) or a section over 4 GiB.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/scene/scene.h"

namespace tessera {

// Serialises the scene (live nodes from the root, what they reach). O(size of the scene).
Expected<std::vector<uint8_t>> saveScene(const Scene& scene);
// saveScene into a file; errors name the path.
Status saveSceneFile(const std::string& path, const Scene& scene);

// Builds a Scene from .tsc bytes; `name` is the file name used in messages.
Expected<Scene> loadScene(std::span<const uint8_t> data, const std::string& name);
// Reads the file and loads it; messages name the path.
Expected<Scene> loadSceneFile(const std::string& path);

// True when `data` starts with the .tsc magic (for callers choosing a loader by contents).
bool isTscData(std::span<const uint8_t> data);

}  // namespace tessera
