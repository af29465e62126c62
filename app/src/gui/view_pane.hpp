#pragma once
// One view's pane: its caption over its VTK render window. The render window is a native
// child window (QVTKOpenGLStereoWidget, a QVTKOpenGLWindow in a window container), not a
// QOpenGLWidget: Qt then does not compose the whole top-level window through OpenGL each
// time one view draws. On this project's machine (llvmpipe) that composition cost 14-20 ms
// of every step of a camera drag with three views shown (bsr_gui_bench, BM_CameraDrag). The
// native window's events reach the widget and its parents as before (QVTKOpenGLStereoWidget
// forwards them), files dropped on a view included.
#include <QWidget>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>

class QLabel;
class QVTKOpenGLStereoWidget;

namespace bsr::gui {

class ViewPane : public QWidget {
  Q_OBJECT

 public:
  explicit ViewPane(const QString& name, QWidget* parent = nullptr);
  ~ViewPane() override;

  // The pane's render window, with the widget's interactor.
  vtkGenericOpenGLRenderWindow* window() const { return window_; }
  // The widget the render window draws in (for its place on screen).
  QWidget* view_widget() const;
  void set_caption(const QString& text);
  QString caption() const;

 private:
  QLabel* caption_ = nullptr;
  QVTKOpenGLStereoWidget* widget_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
};

}  // namespace bsr::gui
