#pragma once
// VTK's CPU ray cast, cut as the paper cuts: a clip polygon removes what lies in front of its
// plane only where the polygon covers the screen. vtkFixedPointVolumeRayCastMapper clips every
// ray by every plane, and the removed region (the half-space in front of the plane, within the
// polygon's prism of view rays) is not an intersection of half-spaces, so planes alone cannot
// say it. Here one frame is cast in three passes into the mapper's one image, each pass
// over a span of every row: left of the prism and right of it with no clipping plane, then
// inside it with the planes. A pass writes only the pixels inside its rows' bounds
// (vtkFixedPointVolumeRayCastHelper.h, VTKKWRCHelper_OuterInitialization), and the polygon is
// convex, so each row's inside pixels (pixel centres inside the projection) are one span.
// Every ray is cast once, so a frame costs its rays (uncut outside the projection, cut inside)
// plus two more thread launches. On the frog at 512x512, 2 cores (bsr_view_bench,
// BM_VtkCutFrame, one interleaved run, medians of 8): no cut 156 ms a frame, whole plane 77.7,
// a polygon a quarter of the radius on a side 131. Uncut rays cost more than cut ones here,
// so the polygon's frame lies between the two.
//
// The prism is given per frame in display pixels, as the surfaces' fragment shader has it
// (vtk_bridge/src/internal/prism_cut.hpp): edge k is e_k(x, y) = a x + b y + c, the pixel
// centre (x, y) is inside where every e_k >= 0.
#include <vtkFixedPointVolumeRayCastMapper.h>

#include <vector>

#include "bsrVtkVolumeModule.h"  // BSRVTKVOLUME_EXPORT

class BSRVTKVOLUME_EXPORT vtkBSRPrismRayCastMapper : public vtkFixedPointVolumeRayCastMapper {
 public:
  static vtkBSRPrismRayCastMapper* New();
  vtkTypeMacro(vtkBSRPrismRayCastMapper, vtkFixedPointVolumeRayCastMapper)

      static constexpr int MaximumEdges = 8;

  // The clipping planes cut only the rays inside the prism; zero edges: they cut no ray (a
  // polygon seen edge-on covers no pixel). edges: numberOfEdges rows of (a, b, c). Read at
  // the next Render; per-frame state, like a shader's uniforms, so the mapper is not Modified.
  void SetPrism(int numberOfEdges, const float (*edges)[3]);
  // No prism: the planes cut every ray, as vtkFixedPointVolumeRayCastMapper's do.
  void RemovePrism();
  bool GetPrismOn() const { return this->PrismOn; }

  void Render(vtkRenderer* ren, vtkVolume* vol) override;

  // The rays the last Render cast inside the prism, with the planes; 0 without a prism.
  long long GetLastPrismRays() const { return this->LastPrismRays; }

 protected:
  vtkBSRPrismRayCastMapper() = default;
  ~vtkBSRPrismRayCastMapper() override = default;

 private:
  vtkBSRPrismRayCastMapper(const vtkBSRPrismRayCastMapper&) = delete;
  void operator=(const vtkBSRPrismRayCastMapper&) = delete;

  // Each row's span inside the prism (PrismSpans, a > b where none), and the frame's own row
  // bounds (SavedRowBounds); false where no ray of the image lies inside.
  bool ComputePrismSpans(vtkRenderer* ren);
  enum class Part { Left, Right, Inside };
  // The frame's row bounds narrowed to one part of every row.
  void SetRowsTo(Part part);
  bool InsidePrism(double x, double y) const;

  bool PrismOn = false;
  int PrismEdges = 0;
  double PrismEdge[MaximumEdges][3] = {};
  std::vector<int> SavedRowBounds, PrismSpans;
  long long LastPrismRays = 0;
};
