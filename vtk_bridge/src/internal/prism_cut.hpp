#pragma once
// The paper's polygon cut in VTK's surfaces: what lies in front of the cut's plane and inside
// the polygon's projection on the screen is removed, the rest stays. A vtkPlane clips a whole
// half-space and clipping planes only intersect, so the surfaces' fragment shader does it: a
// fragment at window position (x, y) and depth z is discarded where every edge function of the
// projected polygon is non-negative and z lies nearer than the plane's depth there,
// z < a + b x + c y (window coordinates, the frame's projection, as gl_FragCoord has them).
#include <vector>

#include <vtkActor.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <glm/glm.hpp>

#include "bsr/clip_polygon.hpp"

namespace bsr::vtk::detail {

// One frame's cut: edge k is e_k(x, y) = edge[k].x x + edge[k].y y + edge[k].z, non-negative
// inside; plane: window depth a + b x + c y as (a, b, c). on = 0: nothing is cut.
struct PrismUniforms {
  int on = 0;
  int edges = 0;
  float edge[ClipPolygon::kMaxVertices][3] = {};
  float plane[3] = {0.0f, 0.0f, 0.0f};
};

// The polygon (world mm) projected by the renderer's active camera and viewport. Off where the
// projection has no interior (the polygon seen edge-on, or zero area).
PrismUniforms prism_uniforms(vtkRenderer* renderer, const std::vector<glm::dvec3>& polygon);

// Adds the cut to the actor's fragment shader, off until set_prism_uniforms turns it on.
void add_prism_cut(vtkActor* actor);
void set_prism_uniforms(vtkActor* actor, const PrismUniforms& u);

// The GPU ray cast (vtkGPUVolumeRayCastMapper), whose clipping planes shorten each ray's
// sample range (//VTK::Clipping::Init in its fragment shader): with the polygon on, only the
// rays inside the projection are shortened, so the planes cut inside the prism alone; a
// projection with no interior (u.on == 0) cuts no ray. Off: the planes cut every ray.
void add_prism_cut(vtkVolume* volume);
void set_prism_uniforms(vtkVolume* volume, vtkRenderer* renderer, bool polygon,
                        const PrismUniforms& u);

}  // namespace bsr::vtk::detail
