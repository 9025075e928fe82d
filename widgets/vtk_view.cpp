#include "vtk_view.h"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

namespace lchf::widgets {

void VtkView::setDefaultSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setAlphaBufferSize(8);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
  render_window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  render_window_->SetReadyForRendering(false);
  render_window_->SetFrameBlitModeToNoBlit();
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  render_window_->AddRenderer(renderer_);
  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  interactor_->SetRenderWindow(render_window_);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor_->SetInteractorStyle(style);
  interactor_->EnableRenderOff();  // renders happen in paintGL only

  auto forward = [](vtkObject* caller, unsigned long event_id, void* client_data, void* call_data) {
    static_cast<VtkView*>(client_data)->onRenderWindowEvent(caller, event_id, call_data);
  };
  vtkNew<vtkCallbackCommand> callback;
  callback->SetClientData(this);
  callback->SetCallback(forward);
  render_window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, callback);
  render_window_->AddObserver(vtkCommand::WindowIsCurrentEvent, callback);
  render_window_->AddObserver(vtkCommand::WindowFrameEvent, callback);
}

VtkView::~VtkView() {
  if (gl_ready_) {
    makeCurrent();
    render_window_->Finalize();
    doneCurrent();
  }
  render_window_->RemoveAllObservers();
}

void VtkView::onRenderWindowEvent(vtkObject*, unsigned long event_id, void* call_data) {
  switch (event_id) {
    case vtkCommand::WindowMakeCurrentEvent: {
      // Not QOpenGLWidget::makeCurrent(): it re-binds Qt's framebuffer behind VTK's state
      // cache and VTK then draws into an incomplete framebuffer (blank view).
      QOpenGLContext* ctx = context();
      if (ctx != nullptr && QOpenGLContext::currentContext() != ctx) ctx->makeCurrent(ctx->surface());
      break;
    }
    case vtkCommand::WindowIsCurrentEvent: {
      bool& is_current = *static_cast<bool*>(call_data);
      is_current = context() != nullptr && QOpenGLContext::currentContext() == context();
      break;
    }
    case vtkCommand::WindowFrameEvent:
      if (!in_paint_) update();
      break;
    default:
      break;
  }
}

void VtkView::initializeGL() {
  render_window_->SetOwnContext(0);
  render_window_->SetReadyForRendering(true);
  render_window_->OpenGLInitContext();
  gl_ready_ = true;
}

void VtkView::resizeGL(int w, int h) {
  const qreal dpr = devicePixelRatioF();
  interactor_->UpdateSize(static_cast<int>(w * dpr), static_cast<int>(h * dpr));
  render_window_->SetSize(static_cast<int>(w * dpr), static_cast<int>(h * dpr));
}

void VtkView::paintGL() {
  if (!gl_ready_) return;
  in_paint_ = true;
  vtkOpenGLState* state = render_window_->GetState();
  state->Reset();
  state->Push();
  render_window_->Render();
  // The render may have switched contexts (progress events repainting other widgets).
  if (QOpenGLContext::currentContext() != context()) makeCurrent();
  QOpenGLFunctions* f = context()->functions();
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  int* size = render_window_->GetRenderFramebuffer()->GetLastSize();
  render_window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  // Force alpha to 1: Mesa otherwise blends the view with whatever is behind the window.
  f->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->Pop();
  in_paint_ = false;
}

void VtkView::requestRender() { update(); }

vtkRenderer* VtkView::renderer() const { return renderer_; }
vtkGenericOpenGLRenderWindow* VtkView::renderWindow() const { return render_window_; }
vtkGenericRenderWindowInteractor* VtkView::interactor() const { return interactor_; }

QPointF VtkView::toDisplay(QPointF p) const {
  const qreal dpr = devicePixelRatioF();
  return {p.x() * dpr, height() * dpr - p.y() * dpr - 1.0};  // as SetEventInformationFlipY
}

QPointF VtkView::widgetPosOfWorld(double x, double y, double z) const {
  renderer_->SetWorldPoint(x, y, z, 1.0);
  renderer_->WorldToDisplay();
  const double* d = renderer_->GetDisplayPoint();
  return fromDisplay({d[0], d[1]});
}

QPointF VtkView::fromDisplay(QPointF d) const {
  const qreal dpr = devicePixelRatioF();
  return {d.x() / dpr, (height() * dpr - 1.0 - d.y()) / dpr};
}

void VtkView::setEventInformation(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  const qreal dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(pos.x() * dpr), static_cast<int>(pos.y() * dpr),
                                        (modifiers & Qt::ControlModifier) ? 1 : 0,
                                        (modifiers & Qt::ShiftModifier) ? 1 : 0);
}

void VtkView::mousePressEvent(QMouseEvent* event) {
  press_pos_ = event->position();
  setEventInformation(event->position(), event->modifiers());
  switch (event->button()) {
    case Qt::LeftButton: interactor_->InvokeEvent(vtkCommand::LeftButtonPressEvent); break;
    case Qt::MiddleButton: interactor_->InvokeEvent(vtkCommand::MiddleButtonPressEvent); break;
    case Qt::RightButton: interactor_->InvokeEvent(vtkCommand::RightButtonPressEvent); break;
    default: break;
  }
  update();
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  setEventInformation(event->position(), event->modifiers());
  switch (event->button()) {
    case Qt::LeftButton: interactor_->InvokeEvent(vtkCommand::LeftButtonReleaseEvent); break;
    case Qt::MiddleButton: interactor_->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent); break;
    case Qt::RightButton: interactor_->InvokeEvent(vtkCommand::RightButtonReleaseEvent); break;
    default: break;
  }
  update();
  if ((event->position() - press_pos_).manhattanLength() < 3.0) emit clicked(event->position(), event->button(), event->modifiers());
}

void VtkView::mouseMoveEvent(QMouseEvent* event) {
  setEventInformation(event->position(), event->modifiers());
  interactor_->InvokeEvent(vtkCommand::MouseMoveEvent);
  update();
}

void VtkView::wheelEvent(QWheelEvent* event) {
  setEventInformation(event->position(), event->modifiers());
  if (event->angleDelta().y() > 0) interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
  else if (event->angleDelta().y() < 0) interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
  update();
}

}  // namespace lchf::widgets
