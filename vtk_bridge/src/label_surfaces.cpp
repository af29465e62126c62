// The label surfaces of the VTK surface view (internal/label_surfaces.hpp).
#include "internal/label_surfaces.hpp"

#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkDiscreteMarchingCubes.h>
#include <vtkExtractVOI.h>
#include <vtkImageConstantPad.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <array>
#include <limits>

#include "internal/vtk_checks.hpp"

namespace bsr::vtk::detail {

std::vector<vtkSmartPointer<vtkActor>> extract_label_surfaces(
    vtkImageData* labels, const Volume& v, const std::vector<Substance>& substances,
    bool marching_cubes, int smoothing_iterations, io::VtkErrorTrap& trap) {
  // One pass for every label's bounding box, so each extraction runs on its own box only.
  struct Box {
    std::array<std::int64_t, 3> lo{std::numeric_limits<std::int64_t>::max(),
                                   std::numeric_limits<std::int64_t>::max(),
                                   std::numeric_limits<std::int64_t>::max()};
    std::array<std::int64_t, 3> hi{-1, -1, -1};
  };
  std::vector<Box> boxes(65536);
  std::size_t idx = 0;
  for (std::int64_t k = 0; k < v.dims[2]; ++k) {
    for (std::int64_t j = 0; j < v.dims[1]; ++j) {
      for (std::int64_t i = 0; i < v.dims[0]; ++i, ++idx) {
        Box& b = boxes[v.labels[idx]];
        const std::int64_t p[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          b.lo[a] = std::min(b.lo[a], p[a]);
          b.hi[a] = std::max(b.hi[a], p[a]);
        }
      }
    }
  }
  std::vector<vtkSmartPointer<vtkActor>> actors(substances.size());
  for (std::size_t s = 0; s < substances.size(); ++s) {
    const Box& b = boxes[substances[s].label];
    if (b.hi[0] < 0) continue;
    int extent[6];
    for (int a = 0; a < 3; ++a) {
      // One voxel of margin, so the surface closes at the box (and the grid's) faces.
      const std::size_t lo = 2 * static_cast<std::size_t>(a);
      extent[lo] = static_cast<int>(std::max<std::int64_t>(0, b.lo[a] - 1));
      extent[lo + 1] = static_cast<int>(std::min<std::int64_t>(v.dims[a] - 1, b.hi[a] + 1));
    }
    auto voi = vtkSmartPointer<vtkExtractVOI>::New();
    voi->SetInputData(labels);
    voi->SetVOI(extent);
    // A substance touching the grid's faces must be closed there too (BSR treats outside
    // the grid as background): pad the box with one layer of background all round.
    auto pad = vtkSmartPointer<vtkImageConstantPad>::New();
    pad->SetInputConnection(voi->GetOutputPort());
    pad->SetConstant(0.0);
    pad->SetOutputWholeExtent(extent[0] - 1, extent[1] + 1, extent[2] - 1, extent[3] + 1,
                              extent[4] - 1, extent[5] + 1);
    vtkSmartPointer<vtkPolyDataAlgorithm> contour;
    if (marching_cubes) {
      auto mc = vtkSmartPointer<vtkDiscreteMarchingCubes>::New();
      mc->SetValue(0, substances[s].label);
      mc->ComputeNormalsOff();
      mc->SetInputConnection(pad->GetOutputPort());
      contour = mc;
    } else {
      auto fe = vtkSmartPointer<vtkDiscreteFlyingEdges3D>::New();
      fe->SetValue(0, substances[s].label);
      fe->ComputeNormalsOff();
      fe->SetInputConnection(pad->GetOutputPort());
      contour = fe;
    }
    trap.watch(contour);
    vtkAlgorithmOutput* last = contour->GetOutputPort();
    vtkSmartPointer<vtkWindowedSincPolyDataFilter> smooth;
    if (smoothing_iterations > 0) {
      smooth = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
      smooth->SetInputConnection(last);
      smooth->SetNumberOfIterations(smoothing_iterations);
      smooth->SetPassBand(0.1);
      smooth->BoundarySmoothingOff();
      smooth->NonManifoldSmoothingOn();
      smooth->NormalizeCoordinatesOn();
      last = smooth->GetOutputPort();
    }
    auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
    normals->SetInputConnection(last);
    normals->SplittingOff();
    normals->ConsistencyOn();
    normals->AutoOrientNormalsOff();
    normals->Update();
    check(trap, "surface extraction");
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(normals->GetOutput());
    mapper->ScalarVisibilityOff();
    trap.watch(mapper);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actors[s] = actor;
  }
  return actors;
}

}  // namespace bsr::vtk::detail
