#include "bsr_vtk/side_by_side.hpp"

#include <vtkActor2D.h>
#include <vtkImageData.h>
#include <vtkImageMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <cstdlib>

#include "bsr/error.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/offscreen_window.hpp"

namespace bsr::vtk {

Frame side_by_side(const std::vector<const Frame*>& frames,
                   const std::vector<std::string>& captions) {
  if (frames.empty()) throw Error("side_by_side: no frames");
  if (captions.size() != frames.size()) throw Error("side_by_side: one caption per frame");
  const int h = frames[0]->height;
  int w = 0;
  for (const Frame* f : frames) {
    if (!f || f->height != h || f->width <= 0) {
      throw Error("side_by_side: frames must have one height");
    }
    w += f->width;
  }
  auto window = new_offscreen_window("captioned pictures (VTK's text)");
  window->SetSize(w, h);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(0, 0, 0);
  window->AddRenderer(renderer);
  int x = 0;
  std::vector<vtkSmartPointer<vtkImageData>> images;  // alive until rendered
  for (std::size_t i = 0; i < frames.size(); ++i) {
    images.push_back(frame_to_image(*frames[i]));
    auto mapper = vtkSmartPointer<vtkImageMapper>::New();
    mapper->SetInputData(images.back());
    mapper->SetColorWindow(255.0);
    mapper->SetColorLevel(127.5);
    auto actor = vtkSmartPointer<vtkActor2D>::New();
    actor->SetMapper(mapper);
    actor->SetPosition(x, 0);
    renderer->AddActor2D(actor);
    auto text = vtkSmartPointer<vtkTextActor>::New();
    text->SetInput(captions[i].c_str());
    text->GetTextProperty()->SetFontSize(std::max(10, h / 28));
    text->GetTextProperty()->SetColor(1.0, 1.0, 1.0);
    text->GetTextProperty()->SetVerticalJustificationToTop();
    text->SetPosition(x + 6, h - 6);
    renderer->AddActor2D(text);
    x += frames[i]->width;
  }
  window->Render();
  return read_window(window);
}

}  // namespace bsr::vtk
