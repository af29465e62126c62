#include "bsr_vtk/frame_image.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkErrorCode.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include "bsr/error.hpp"

namespace bsr::vtk {

vtkSmartPointer<vtkImageData> frame_to_image(const Frame& frame) {
  if (frame.width <= 0 || frame.height <= 0 || frame.rgba.size() != frame.pixel_count() * 4) {
    throw Error("frame_to_image: the frame is empty or inconsistent");
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(frame.width, frame.height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  auto* dst = static_cast<unsigned char*>(image->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(frame.width) * 4;
  for (int y = 0; y < frame.height; ++y) {
    std::memcpy(dst + static_cast<std::size_t>(frame.height - 1 - y) * row,
                frame.rgba.data() + static_cast<std::size_t>(y) * row, row);
  }
  return image;
}

void write_png(const Frame& frame, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error("cannot write '" + path + "': folder '" + dir.string() + "' does not exist");
  }
  const fs::path tmp = dir / (".~" + target.filename().string() + ".tmp");

  // The PNG is opaque: the frame's colour already has the background composited in, and a
  // viewer showing alpha would turn the background white.
  auto image = vtkSmartPointer<vtkImageData>::New();
  {
    auto rgba = frame_to_image(frame);
    image->SetDimensions(frame.width, frame.height, 1);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    const auto* src = static_cast<const unsigned char*>(rgba->GetScalarPointer());
    auto* dst = static_cast<unsigned char*>(image->GetScalarPointer());
    for (std::size_t i = 0; i < frame.pixel_count(); ++i) {
      std::memcpy(dst + i * 3, src + i * 4, 3);
    }
  }
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  // VTK reports write failures as ErrorEvents and an error code, not exceptions.
  bool vtk_error = false;
  auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
  observer->SetClientData(&vtk_error);
  observer->SetCallback(
      [](vtkObject*, unsigned long, void* flag, void*) { *static_cast<bool*>(flag) = true; });
  writer->AddObserver(vtkCommand::ErrorEvent, observer);
  writer->SetFileName(tmp.string().c_str());
  writer->SetInputData(image);
  writer->Write();
  if (vtk_error || writer->GetErrorCode() != vtkErrorCode::NoError) {
    fs::remove(tmp, ec);
    throw Error("cannot write '" + path +
                "': " + vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode()));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot write '" + path + "': " + ec.message());
  }
}

Frame read_png(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such PNG file");
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!reader->CanReadFile(path.c_str())) throw Error(path + ": not a PNG file");
  reader->SetFileName(path.c_str());
  reader->Update();
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
    throw Error(path + ": VTK could not read it");
  vtkImageData* image = reader->GetOutput();
  int d[3];
  image->GetDimensions(d);
  const int comps = image->GetNumberOfScalarComponents();
  if (image->GetScalarType() != VTK_UNSIGNED_CHAR || (comps != 3 && comps != 4) || d[2] != 1) {
    throw Error(path + ": not an 8-bit RGB or RGBA image");
  }
  Frame f;
  f.width = d[0];
  f.height = d[1];
  f.rgba.assign(f.pixel_count() * 4, 255);
  const auto* src = static_cast<const unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const unsigned char* p =
          src + (static_cast<std::size_t>(f.height - 1 - y) * f.width + x) * comps;
      for (int c = 0; c < comps; ++c)
        f.rgba[4 * (static_cast<std::size_t>(y) * f.width + x) + c] = p[c];
    }
  }
  return f;
}

Frame read_window(vtkRenderWindow* window) {
  const int* size = window->GetSize();
  const int w = size[0], h = size[1];
  if (w <= 0 || h <= 0) throw Error("read_window: the window has no pixels");
  auto pixels = vtkSmartPointer<vtkUnsignedCharArray>::New();
  window->GetPixelData(0, 0, w - 1, h - 1, 0, pixels);
  if (pixels->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h) {
    throw Error("read_window: VTK returned " + std::to_string(pixels->GetNumberOfTuples()) +
                " pixels for a " + std::to_string(w) + "x" + std::to_string(h) + " window");
  }
  Frame f;
  f.width = w;
  f.height = h;
  f.rgba.assign(f.pixel_count() * 4, 255);
  const int comps = pixels->GetNumberOfComponents();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const unsigned char* p =
          pixels->GetPointer(static_cast<vtkIdType>((h - 1 - y) * w + x) * comps);
      for (int c = 0; c < 3; ++c) f.rgba[4 * (static_cast<std::size_t>(y) * w + x) + c] = p[c];
    }
  }
  return f;
}

}  // namespace bsr::vtk
