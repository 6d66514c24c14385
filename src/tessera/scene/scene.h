// The scene hierarchy — seed 002 §2–4 "Scene graph management" (hierarchical transforms ⟨sR∣T⟩,
// local and world transforms, geometric update UpdateGS with the minimal set of update roots,
// render-state update UpdateRS by push/pop, controllers) and seed 000 "Scene graphs" (a tree of
// transforms over shared geometry; instancing).
//
// Layout (DESIGN.md "Data-oriented scene"). Every node lives in one slot of flat pre-order
// structure-of-arrays, so the subtree of slot s is [s, s + subtree_size[s]). Passes are loops
// over those arrays; there is no node object, no virtual call and no heap object per node in a
// pass. A node is named by a stable NodeId (ids are never reused, so a stale id is rejected, not
// silently aliased); id → slot and slot → id maps translate. Besides the SceneArrays contract
// (scene_arrays.h) the slots hold the local transform, the model bound of geometry, a dirty byte,
// the kind payload index and the name.
//
// Seed semantics kept, seed classes not: a changed local transform marks its node; update()
// recomputes world transforms for the dirty subtrees only (transforms down) and world bounds
// children-first for those subtrees and their ancestors only (bounds up), which is the seed's
// "minimal set of update roots" without the recursion.
//
// Transforms are ⟨sR∣T⟩ with uniform scale (core Transform). NON-UNIFORM SCALE RULE: it is not
// representable in a node transform (Transform has one scalar scale), and setLocal() rejects a
// `rotation` that is not orthonormal (|RᵀR − I| > 1e-3 or det R < 0), so shear or non-uniform
// scale cannot be smuggled in through the matrix. A mesh needing it is scaled in model space
// (its model bounds are then computed from the scaled vertices). This keeps bounds exact in form
// (sphere radius × s) and normals right (normals transform by R alone).
//
// Bounds: every slot has a world sphere and a world box. Geometry leaf: sphere = model sphere
// transformed (centre by the transform, radius × s); box = AABB of the transformed model box
// (centre transformed, half-extent |sR|·e). Interior: box = union of the children's boxes;
// sphere = centre of that box with radius max over children (|c_child − c| + r_child), which
// encloses every child sphere, does not depend on child order and costs one pass (documented
// choice instead of a chain of Sphere::merge). Switch and LOD nodes bound ALL their children,
// so flipping a switch or an LOD choice needs no bound update; culling reads active_child.
// Nodes with no geometry below (lights, cameras, empty groups) have empty bounds.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/core/transform.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/sphere.h"
#include "tessera/lod/decimate.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/scene/scene_arrays.h"

namespace tessera {

class Scene;

// ---- Shared resources (seed 002 "explicit sharing"): held by the Scene, named by handle. ----

struct MeshHandle {
  static constexpr uint32_t kInvalid = std::numeric_limits<uint32_t>::max();
  uint32_t index = kInvalid;
  constexpr bool valid() const { return index != kInvalid; }
  friend constexpr bool operator==(MeshHandle, MeshHandle) = default;
};
struct MaterialHandle {
  static constexpr uint32_t kInvalid = std::numeric_limits<uint32_t>::max();
  uint32_t index = kInvalid;
  constexpr bool valid() const { return index != kInvalid; }
  friend constexpr bool operator==(MaterialHandle, MaterialHandle) = default;
};
struct TextureHandle {
  static constexpr uint32_t kInvalid = std::numeric_limits<uint32_t>::max();
  uint32_t index = kInvalid;
  constexpr bool valid() const { return index != kInvalid; }
  friend constexpr bool operator==(TextureHandle, TextureHandle) = default;
};

// A mesh with its model-space bounds, computed once when the mesh is added: box = AABB of all
// positions; sphere = centre of that box, radius = the largest distance from it to a position.
// A mesh added with addClodMesh also carries its collapse sequence (seed 002 §19 continuous
// LOD): the renderer then draws each instance at the level whose error covers at most
// clod_pixel_error pixels, and the bounds cover every level (optimal placement can move a
// vertex outside the full-detail hull).
struct MeshResource {
  TriangleMesh mesh;
  Sphere model_sphere;
  Aabb model_box;
  std::shared_ptr<const CollapseSequence> clod;  // null: drawn as is
  float clod_pixel_error = 1;
};

struct Material {
  Vec4f base_color{1, 1, 1, 1};  // RGBA in [0, 1]
  Vec3f specular{0, 0, 0};
  float shininess = 0;
  TextureHandle texture;      // invalid = untextured
  bool alpha_cutout = false;  // texels with alpha < 0.5 are not drawn (impostors); not streamed
  bool operator==(const Material&) const = default;
};

// ---- Node kind payloads ----

// Child i of a LOD node is selected while the distance d from the world-space LOD centre to the
// eye lies in [ranges[i].near, ranges[i].far). Hysteresis: the previous choice is kept while d is
// within [near − hysteresis, far + hysteresis) of its own range, so an eye hovering on a boundary
// does not flip the level every frame. Distances are world units. No range holding d = no child.
struct LodRange {
  float near = 0;
  float far = 0;
  bool operator==(const LodRange&) const = default;
};
struct LodParams {
  Vec3f center{};                // model space of the LOD node
  std::vector<LodRange> ranges;  // one per child, in child order
  float hysteresis = 0;          // ≥ 0, world units
  bool operator==(const LodParams&) const = default;
};

// A billboard turns its subtree towards the camera (updateBillboards). Its world transform is
// parent ∘ local ∘ ⟨F∣0⟩ with F the facing rotation it last computed (identity at first).
//  - kScreenAligned: the world rotation becomes [right, up, −view_dir] (local +z towards the
//    viewer, local +y along the camera's up), whatever the parent's rotation.
//  - kAxisAligned: F is a rotation about the local `axis` only (trees, lamp posts), chosen so
//    the local +z turns as close as possible to the eye; `axis` must not be parallel to +z.
enum class BillboardMode : uint8_t { kScreenAligned, kAxisAligned };
struct BillboardParams {
  BillboardMode mode = BillboardMode::kScreenAligned;
  Vec3f axis{0, 1, 0};  // kAxisAligned: local rotation axis (kept as given, normalized when used)
  bool operator==(const BillboardParams&) const = default;
};

// A directional light shines along its node's world −z axis; a point light sits at its node's
// world origin.
enum class LightType : uint8_t { kDirectional, kPoint };
struct Light {
  LightType type = LightType::kDirectional;
  Vec3f color{1, 1, 1};
  float intensity = 1;
  bool operator==(const Light&) const = default;
};

// Minimal camera parameters carried by a kCamera node (scene/camera.h has the full Camera).
// The eye frame comes from the node's world transform: looking down local −z, up = local +y.
struct CameraNodeParams {
  float fov_y = 1.04719755f;  // vertical field of view, radians
  float aspect = 1;           // width / height
  float near = 0.1f;
  float far = 1000;
  bool operator==(const CameraNodeParams&) const = default;
};
struct CameraNodeFrame {
  Vec3f eye, direction, up, right;  // world space; direction, up, right orthonormal
};

// ---- Render state (seed 002 §3–4 UpdateRS) ----

enum class CullMode : uint8_t { kBack, kFront, kNone };
enum class Shading : uint8_t { kFlat, kGouraud, kPhong };
enum class StateType : uint8_t {
  kMaterial,
  kTexture,
  kLights,
  kCullMode,
  kDepthTest,
  kWireframe,
  kShading,
};
inline constexpr int kStateTypeCount = 7;

// The states attached at one node; `mask` bit (1 << StateType) says which are attached.
struct StateAttachments {
  uint8_t mask = 0;
  MaterialHandle material;
  TextureHandle texture;
  std::vector<NodeId> lights;  // light nodes lighting this subtree
  CullMode cull_mode = CullMode::kBack;
  bool depth_test = true;
  bool wireframe = false;
  Shading shading = Shading::kGouraud;
  bool has(StateType t) const { return (mask >> int(t)) & 1; }
};

// Effective render state of a node: the push/pop of the attachments along the root → node path.
// Lights accumulate (root first, duplicates dropped); every other state is overridden by the
// deepest attachment. material: deepest attached material, else a geometry node's own material.
// texture: deepest attached texture, else the effective material's texture. Defaults: no
// material, no texture, cull back faces, depth test on, wireframe off, Gouraud shading.
struct RenderState {
  MaterialHandle material;
  TextureHandle texture;
  std::vector<NodeId> lights;
  CullMode cull_mode = CullMode::kBack;
  bool depth_test = true;
  bool wireframe = false;
  Shading shading = Shading::kGouraud;
  bool operator==(const RenderState&) const = default;
};
// Per-slot compact form for draw-list building: the lights are effectiveLights(state).
struct EffectiveState {
  MaterialHandle material;
  TextureHandle texture;
  uint32_t light_begin = 0;
  uint32_t light_count = 0;
  CullMode cull_mode = CullMode::kBack;
  bool depth_test = true;
  bool wireframe = false;
  Shading shading = Shading::kGouraud;
};

// ---- Controllers (seed 002 §3 UpdateWorldData: controllers step time-varying values) ----

// An open extension point (an interface, STYLE.md): a controller steps values of the node it is
// attached to — its local transform (Scene::setLocal), switch index, material — to time t.
// Controllers live in a list beside the hot arrays and are stepped only when present.
class Controller {
 public:
  virtual ~Controller() = default;
  // Steps to time t (seconds); returns true if it changed anything.
  virtual bool update(double t, Scene& scene, NodeId node) = 0;
};

// local(t) = base ∘ ⟨R(axis, ω t)∣0⟩: spins the node about its own `axis` at ω rad/s.
class RotationController final : public Controller {
 public:
  RotationController(Vec3f axis, float radians_per_second, const Transform& base);
  bool update(double t, Scene& scene, NodeId node) override;
  Vec3f axis() const { return axis_; }
  float radiansPerSecond() const { return speed_; }
  const Transform& base() const { return base_; }

 private:
  Vec3f axis_;
  float speed_;
  Transform base_;
};

struct ControllerId {
  static constexpr uint32_t kInvalid = std::numeric_limits<uint32_t>::max();
  uint32_t value = kInvalid;
  constexpr bool valid() const { return value != kInvalid; }
  friend constexpr bool operator==(ControllerId, ControllerId) = default;
};

// What the last update() did, for tests and benchmarks.
struct UpdateStats {
  uint32_t controllers_run = 0;
  uint32_t update_roots = 0;           // minimal set of dirty subtree roots
  uint32_t transforms_recomputed = 0;  // slots whose world transform was recomputed
  uint32_t bounds_recomputed = 0;      // slots whose world bounds were recomputed
  bool render_state_recomputed = false;
};

// ---- The scene ----

// n = node count below. Node ids start at 0 (the root, a kGroup created by the constructor).
class Scene {
 public:
  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // ---- Resources. O(1) amortized (addMesh: O(vertices) for the bounds). ----
  MeshHandle addMesh(TriangleMesh mesh);
  // A continuous-LOD mesh: the resource's mesh is the sequence's full detail (with its
  // normals). Error: a negative or non-finite pixel error, or an empty sequence.
  Expected<MeshHandle> addClodMesh(std::shared_ptr<const CollapseSequence> sequence,
                                   float pixel_error = 1);
  // Error if the material's texture handle is set but not a texture of this scene.
  Expected<MaterialHandle> addMaterial(const Material& material);
  TextureHandle addTexture(Image image);
  // Accessors assert the handle is valid (programmer error).
  const MeshResource& mesh(MeshHandle h) const;
  const Material& material(MaterialHandle h) const;
  const Image& texture(TextureHandle h) const;
  size_t meshCount() const;
  size_t materialCount() const;
  size_t textureCount() const;

  // ---- Nodes. Each add appends the node as the LAST child of `parent`. ----
  // Cost outside a batch: O(depth) when the new slot is the end of the arrays (parent on the
  // rightmost path, e.g. building depth-first), else one O(n) re-layout. Inside a batch: O(1)
  // amortized, the re-layout happens once at endEdit(). Errors: invalid/removed parent, a parent
  // that cannot have children (geometry, light, camera), a bad transform (see setLocal), an
  // invalid mesh handle or a material handle that is set but unknown.
  Expected<NodeId> addGroup(NodeId parent, const Transform& local = {}, std::string_view name = {});
  Expected<NodeId> addGeometry(NodeId parent, MeshHandle mesh, MaterialHandle material,
                               const Transform& local = {}, std::string_view name = {});
  // Active child starts at 0 (the first child once it exists).
  Expected<NodeId> addSwitch(NodeId parent, const Transform& local = {},
                             std::string_view name = {});
  // Error if a range has far < near or hysteresis < 0 / non-finite values.
  Expected<NodeId> addLod(NodeId parent, LodParams lod, const Transform& local = {},
                          std::string_view name = {});
  Expected<NodeId> addBillboard(NodeId parent, const BillboardParams& billboard,
                                const Transform& local = {}, std::string_view name = {});
  Expected<NodeId> addLight(NodeId parent, const Light& light, const Transform& local = {},
                            std::string_view name = {});
  Expected<NodeId> addCamera(NodeId parent, const CameraNodeParams& camera,
                             const Transform& local = {}, std::string_view name = {});

  // Removes the node and its whole subtree (their controllers and state attachments too; light
  // references to removed lights are dropped). Error for the root or an invalid id.
  // O(n) re-layout outside a batch; O(subtree) inside one (re-layout at endEdit()).
  Status remove(NodeId node);
  // Moves the subtree of `node` to be the last child of `new_parent`, keeping its local
  // transform (so its world transform changes with the new parent). Errors: invalid ids, the
  // root, a new parent inside the node's own subtree (a cycle), a parent that cannot have
  // children. Cycle check O(depth); O(n) re-layout outside a batch, O(1) inside.
  Status reparent(NodeId node, NodeId new_parent);

  // Batched edits: between beginEdit() and the matching endEdit() (nestable), adds, removes and
  // reparents only update the tree links; the arrays are re-laid out in pre-order once, in
  // O(n), at the outermost endEdit(). Within a batch arrays() and slotOf() are stale; setLocal
  // and the other setters work. Batch is the RAII form.
  void beginEdit();
  void endEdit();
  class Batch {
   public:
    explicit Batch(Scene& scene) : scene_(scene) { scene_.beginEdit(); }
    ~Batch() { scene_.endEdit(); }
    Batch(const Batch&) = delete;
    Batch& operator=(const Batch&) = delete;

   private:
    Scene& scene_;
  };

  // ---- Per-node values. O(1) each. ----
  // Sets the local transform and marks the node dirty (its subtree's world transforms and the
  // bounds up to the root are recomputed by the next update()). Errors: invalid id; scale not
  // finite or ≤ 0; rotation not orthonormal with det +1 (tolerance 1e-3); non-finite translation.
  Status setLocal(NodeId node, const Transform& local);
  // nodes[i] gets locals[i], as setLocal in a loop (a repeated id: the last wins), but every
  // entry is checked first and on an error nothing changes; the scattered slots are prefetched
  // so the cache misses overlap (animation systems set thousands of transforms per frame).
  // Error also when the spans differ in length. O(count).
  Status setLocals(std::span<const NodeId> nodes, std::span<const Transform> locals);
  // kSwitch only; index < child count, or kNoSlot for none.
  Status setActiveChild(NodeId node, uint32_t child_index);
  // kGeometry only; changes the node's own material (marks the render state for recomputation).
  Status setMaterial(NodeId node, MaterialHandle material);
  Status setName(NodeId node, std::string_view name);

  // Queries. Unless said otherwise they assert contains(node) (a programmer error).
  bool contains(NodeId node) const;  // a live node of this scene
  NodeId root() const { return NodeId{0}; }
  size_t nodeCount() const;  // live nodes
  NodeKind kind(NodeId node) const;
  const Transform& local(NodeId node) const;
  const Transform& world(NodeId node) const;  // valid after update()
  const Sphere& worldSphere(NodeId node) const;
  const Aabb& worldBox(NodeId node) const;
  const std::string& name(NodeId node) const;
  NodeId parent(NodeId node) const;                     // invalid for the root
  std::vector<NodeId> children(NodeId node) const;      // in order, O(children)
  uint32_t activeChild(NodeId node) const;              // kSwitch / kLod; kNoSlot for none
  MeshHandle meshOf(NodeId node) const;                 // kGeometry
  MaterialHandle materialOf(NodeId node) const;         // kGeometry (its own, not the effective)
  const LodParams& lod(NodeId node) const;              // kLod
  const BillboardParams& billboard(NodeId node) const;  // kBillboard
  const Light& light(NodeId node) const;                // kLight
  const CameraNodeParams& camera(NodeId node) const;    // kCamera
  // Eye frame of a camera node from its world transform (valid after update()). Error if the
  // id is not a live camera node.
  Expected<CameraNodeFrame> cameraFrame(NodeId node) const;

  // Slot maps (outside a batch). slotOf gives kNoSlot for an id that is not live.
  uint32_t slotOf(NodeId node) const;
  NodeId idAt(uint32_t slot) const;
  // The pre-order arrays (scene_arrays.h), valid after update() until the next edit.
  SceneArrays arrays() const;

  // ---- Geometric update (UpdateGS) ----
  // 1. steps every controller (in the order they were added) to time t;
  // 2. one linear pass over the dirty bytes: a dirty slot starts an update root, and its whole
  //    slot range gets world = parent ∘ local (geometry leaves also get their world bounds);
  //    the range is skipped by its size, so nested dirty nodes cost nothing extra;
  // 3. one reverse pass (children first) recomputing interior bounds only for slots in a dirty
  //    range and their ancestors up to the root (each ancestor marked once);
  // 4. if a state was attached/detached or the topology changed, the render-state pass.
  // Cost: O(controllers + n/8 for the byte scan + dirty slots + Σ children of the marked
  // interior nodes); a clean scene costs the byte scan only.
  const UpdateStats& update(double t = 0);
  const UpdateStats& lastUpdateStats() const;

  // Discrete LOD selection for every LOD node, by the distance from its world-space centre to
  // `eye`, with hysteresis (the previous choice per node is remembered). Reads world
  // transforms: call after update(). Changes active_child only, never bounds. O(LOD nodes).
  void selectLod(const Vec3f& eye);
  // Turns every billboard towards the camera (eye position, camera up, view direction, all in
  // world space) and re-runs the geometric update for the billboards' subtrees (their world
  // transforms and the bounds up to the root). O(billboards + their subtrees + ancestors).
  void updateBillboards(const Vec3f& eye, const Vec3f& camera_up, const Vec3f& view_dir);

  // ---- Render state (UpdateRS) ----
  // Attach a state at a node (replacing the same type there; lights add to the node's list).
  // Errors: invalid node, invalid/unknown handle, attachLight with a node that is not a light.
  // O(1); marks the render state for recomputation by the next update() (one O(n) pass).
  Status attachMaterial(NodeId node, MaterialHandle material);
  Status attachTexture(NodeId node, TextureHandle texture);
  Status attachLight(NodeId node, NodeId light);
  Status attachCullMode(NodeId node, CullMode mode);
  Status attachDepthTest(NodeId node, bool enabled);
  Status attachWireframe(NodeId node, bool enabled);
  Status attachShading(NodeId node, Shading shading);
  // Detaches the state of that type (kLights: all the node's lights). No error if none attached.
  Status detach(NodeId node, StateType type);
  Status detachLight(NodeId node, NodeId light);
  // What is attached at the node; nullptr if nothing.
  const StateAttachments* attachments(NodeId node) const;
  // Recomputes the effective states now if needed (update() calls it): one pre-order pass in
  // which the effective state of the parent slot is the top of the seed's state stack.
  void updateRenderState();
  // Effective state of a node (valid after update()/updateRenderState()); error if not live.
  Expected<RenderState> effectiveState(NodeId node) const;
  // Per-slot effective states and the light pool they index, for draw-list building.
  std::span<const EffectiveState> effectiveStates() const;
  std::span<const NodeId> effectiveLights(const EffectiveState& state) const;

  // ---- Controllers ----
  // Error if the node is not live or the controller is null. O(1) amortized.
  Expected<ControllerId> addController(NodeId node, std::unique_ptr<Controller> controller);
  Status removeController(ControllerId id);
  // The controllers attached to a node, in the order they were added (O(controllers)).
  std::vector<const Controller*> controllersOf(NodeId node) const;
  size_t controllerCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera
