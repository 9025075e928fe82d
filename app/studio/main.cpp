// lchf-studio: the desktop application. Thin on purpose: everything lives in widgets/ and core/.
#include <QApplication>
#include <QCommandLineParser>
#include <QTabWidget>
#include <QTimer>

#include "annotation_panel.h"
#include "detector_form.h"
#include "inspector_view.h"
#include "main_window.h"
#include "vtk_view.h"

int main(int argc, char** argv) {
  lchf::widgets::VtkView::setDefaultSurfaceFormat();  // before the QApplication exists
  QApplication app(argc, argv);
  QApplication::setOrganizationName("LCHF Studio");
  QApplication::setApplicationName("lchf-studio");
  QCommandLineParser parser;
  parser.setApplicationDescription("LCHF Studio: 6-DoF object detection and dataset annotation");
  parser.addHelpOption();
  parser.addPositionalArgument("dataset", "BOP dataset folder to open");
  QCommandLineOption frame_option("frame", "Frame index to show first", "index", "0");
  QCommandLineOption forest_option("forest", "Forest file (.lchf) to load; repeat for several objects", "file");
  QCommandLineOption detect_option("detect", "Detect in the first frame shown and open the inspector");
  QCommandLineOption iterations_option("iterations", "Latent-class iterations for --detect", "n");
  QCommandLineOption iteration_option("iteration", "Iteration the inspector shows after --detect (default: the last)", "k");
  QCommandLineOption hypothesis_option("select", "Hypothesis row to highlight after --detect", "row");
  QCommandLineOption annotate_option("annotate", "Open the Annotate tab (the scene's annotation project)");
  QCommandLineOption size_option("size", "Window size, e.g. 1600x1000", "WxH");
  QCommandLineOption screenshot_option("screenshot", "Save a screenshot of the window to FILE and quit", "file");
  for (const auto* o : {&frame_option, &forest_option, &detect_option, &iterations_option, &iteration_option,
                        &hypothesis_option, &annotate_option, &size_option, &screenshot_option}) {
    parser.addOption(*o);
  }
  parser.process(app);

  lchf::widgets::MainWindow window;
  if (parser.isSet(size_option)) {
    const QStringList wh = parser.value(size_option).split('x');
    if (wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
  }
  window.show();
  if (!parser.positionalArguments().isEmpty()) {
    if (window.openDataset(parser.positionalArguments().first())) {
      window.showFrameIndex(parser.value(frame_option).toInt());
    }
  }
  for (const QString& forest : parser.values(forest_option)) window.loadForest(forest);
  if (parser.isSet(annotate_option)) window.tabs()->setCurrentWidget(window.annotation());
  const bool detect = parser.isSet(detect_option);
  auto grab_later = [&window, &parser, &screenshot_option] {
    if (!parser.isSet(screenshot_option)) return;
    const QString file = parser.value(screenshot_option);
    // Let the views lay out and the 3D view render before grabbing.
    QTimer::singleShot(1500, &window, [&window, file] {
      const bool ok = window.grab().save(file);
      QApplication::exit(ok ? 0 : 1);
    });
  };
  if (detect) {
    if (parser.isSet(iterations_option)) window.detectorForm()->setIterations(parser.value(iterations_option).toInt());
    window.tabs()->setCurrentWidget(window.inspector());
    QObject::connect(&window, &lchf::widgets::MainWindow::taskFinished, &window, [&, grab_later](bool ok, bool) {
      if (ok && parser.isSet(iteration_option)) window.inspector()->setIteration(parser.value(iteration_option).toInt());
      if (ok && parser.isSet(hypothesis_option)) window.inspector()->selectHypothesis(parser.value(hypothesis_option).toInt());
      grab_later();
    }, Qt::SingleShotConnection);
    if (!window.detectCurrentFrame()) grab_later();
  } else {
    grab_later();
  }
  return app.exec();
}
