#include "view_pane.hpp"

#include <QVTKOpenGLStereoWidget.h>
#include <QLabel>
#include <QVBoxLayout>

#include <vtkGenericOpenGLRenderWindow.h>

namespace bsr::gui {

ViewPane::ViewPane(const QString& name, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  caption_ = new QLabel(name);
  // Text that changes every frame must not resize the window (a resized view is a new view
  // for BSR): clipped where the pane is narrow, whole in the tooltip.
  caption_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  layout->addWidget(caption_);
  widget_ = new QVTKOpenGLStereoWidget;
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  widget_->setRenderWindow(window_);
  // No multisampling: BSR's image is drawn pixel for pixel (a sample would blend it with its
  // neighbours), the offscreen windows of the bench and the tests render without it
  // (vtk_view.cpp), and under llvmpipe four samples cost a 512x512 window about 10 ms a frame
  // (bsr_gui_bench, BM_CameraDrag, README "The window: first picture and drags").
  window_->SetMultiSamples(0);
  layout->addWidget(widget_, 1);
}

ViewPane::~ViewPane() = default;

QWidget* ViewPane::view_widget() const { return widget_; }

void ViewPane::set_caption(const QString& text) {
  if (caption_->text() == text) return;
  caption_->setText(text);
  caption_->setToolTip(text);
}

QString ViewPane::caption() const { return caption_->text(); }

}  // namespace bsr::gui
