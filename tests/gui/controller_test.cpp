// The controller replaces the window only once a load succeeded: a bad file leaves the window
// as it was (with the reader's one line), a good one replaces it (the progress dialog of the
// load must not belong to the window it replaces); a scene with unsaved changes is replaced
// only once the user saved or discarded them.
#include <QAction>
#include <QMenu>
#include <QtTest/QtTest>

#include <fstream>
#include <string>
#include <vector>

#include "gui/controller.hpp"
#include "gui/main_window.hpp"

namespace bsr::gui {

class ControllerTest : public QObject {
  Q_OBJECT

 private slots:
  void failedLoadsKeepTheWindowGoodOnesReplaceIt() {
    Controller c(vtk::VtkMethod::RaycastCpu, false);
    app::SceneOptions small;
    small.phantom = true;
    small.phantom_dims = "60x72x66";
    small.spacing = "3,3,3";
    QCOMPARE(QString::fromStdString(c.open(small, std::nullopt)), QString());
    MainWindow* first = c.window();
    QVERIFY(first != nullptr);

    const QString bad = QDir::temp().filePath("bsr_controller_test_bad.nrrd");
    { std::ofstream(bad.toStdString()) << "not a nrrd"; }
    app::SceneOptions broken;
    broken.files = {bad.toStdString()};
    const QString error = QString::fromStdString(c.open(broken, std::nullopt));
    QVERIFY2(error.contains(bad), qPrintable(error));
    QVERIFY(c.window() == first);  // still there, still usable
    first->render_all();

    app::SceneOptions other = small;
    other.phantom_dims = "50x60x55";
    QCOMPARE(QString::fromStdString(c.open(other, std::nullopt)), QString());
    QVERIFY(c.window() != nullptr);
    QCOMPARE(c.window()->bsr_renderer().volume().dims[0], std::int64_t{50});
    c.window()->render_all();
    QFile::remove(bad);
  }

  void openingOverUnsavedChangesAsksFirst() {
    Controller c(vtk::VtkMethod::RaycastCpu, false);
    app::SceneOptions small;
    small.phantom = true;
    small.phantom_dims = "50x60x55";
    small.spacing = "3,3,3";
    QCOMPARE(QString::fromStdString(c.open(small, std::nullopt)), QString());
    MainWindow* first = c.window();
    int asked = 0;
    auto answer = MainWindow::UnsavedAnswer::Cancel;
    first->set_unsaved_prompt([&] {
      ++asked;
      return answer;
    });
    Substance s = first->model().substances()[1];
    s.opacity = 0.4f;
    first->set_substance(1, s);
    const QString error = QString::fromStdString(c.open(small, std::nullopt));
    QVERIFY2(error.contains("unsaved changes"), qPrintable(error));
    QCOMPARE(asked, 1);
    QVERIFY(c.window() == first);  // kept, with its edit
    QCOMPARE(c.window()->model().substances()[1].opacity, 0.4f);
    answer = MainWindow::UnsavedAnswer::Discard;
    QCOMPARE(QString::fromStdString(c.open(small, std::nullopt)), QString());
    QCOMPARE(asked, 2);
    QVERIFY(c.window() != nullptr);
    QVERIFY(c.window()->model().substances()[1].opacity != 0.4f);
  }

  // File > Open recent: each file or session that opened is listed first in the window's
  // menu and in the list's file, which the next run reads; the phantom and a failed load are
  // not listed; a list that is not one is reported in one line and replaced by the next open.
  void opensAreRememberedNewestFirstAcrossRuns() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    const std::string list = tmp.filePath("config/recent.json").toStdString();
    // Two small label maps: an 8^3 block of label 1 in a 16^3 grid.
    const auto label_map = [&](const char* name) {
      const std::string path = tmp.filePath(name).toStdString();
      std::ofstream f(path, std::ios::binary);
      f << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\nspacings: 2 2 2\n"
           "encoding: raw\n\n";
      for (int k = 0; k < 16; ++k) {
        for (int j = 0; j < 16; ++j) {
          for (int i = 0; i < 16; ++i) {
            const bool in = i >= 4 && i < 12 && j >= 4 && j < 12 && k >= 4 && k < 12;
            f.put(in ? '\1' : '\0');
          }
        }
      }
      return path;
    };
    const std::string a = label_map("a.nrrd"), b = label_map("b.nrrd");
    const auto scene = [](const std::string& path) {
      app::SceneOptions o;
      o.files = {path};
      return o;
    };
    const QString session = tmp.filePath("plan.json");
    {
      Controller c(vtk::VtkMethod::RaycastCpu, false, list);
      app::SceneOptions phantom;
      phantom.phantom = true;
      phantom.phantom_dims = "40x48x44";
      phantom.spacing = "4,4,4";
      QCOMPARE(QString::fromStdString(c.open(phantom, std::nullopt)), QString());
      QVERIFY(c.recent().entries().empty());
      QMenu* menu = c.window()->recent_menu();
      QVERIFY(menu != nullptr);
      QCOMPARE(menu->actions().size(), 1);  // "(nothing opened yet)", disabled
      QVERIFY(!menu->actions()[0]->isEnabled());
      for (const std::string& f : {a, b, a}) {
        QCOMPARE(QString::fromStdString(c.open(scene(f), std::nullopt)), QString());
      }
      app::SceneOptions missing = scene(tmp.filePath("missing.nrrd").toStdString());
      QVERIFY(!c.open(missing, std::nullopt).empty());
      QCOMPARE(static_cast<int>(c.recent().entries().size()), 2);
      QCOMPARE(QString::fromStdString(c.recent().entries()[0].labels), QString::fromStdString(a));
      QCOMPARE(QString::fromStdString(c.recent().entries()[1].labels), QString::fromStdString(b));
      // The window's menu lists them, and its first entry asks to open a again.
      auto* first = c.window()->findChild<QAction*>("recent_0");
      QVERIFY(first != nullptr);
      QVERIFY2(first->text().contains("a.nrrd"), qPrintable(first->text()));
      QVERIFY(c.window()->findChild<QAction*>("recent_1")->text().contains("b.nrrd"));
      std::vector<app::SceneOptions> asked;
      const auto connection =
          QObject::connect(c.window(), &MainWindow::openRequested, c.window(),
                           [&](const app::SceneOptions& o) { asked.push_back(o); });
      first->trigger();
      QObject::disconnect(connection);
      QCOMPARE(static_cast<int>(asked.size()), 1);
      QCOMPARE(QString::fromStdString(asked[0].files.at(0)), QString::fromStdString(a));
      c.window()->save_session_to(session.toStdString());
      QCOMPARE(QString::fromStdString(c.open_session(session.toStdString())), QString());
      QCOMPARE(QString::fromStdString(c.recent().entries()[0].session), session);
    }
    Controller next(vtk::VtkMethod::RaycastCpu, false, list);
    QCOMPARE(static_cast<int>(next.recent().entries().size()), 3);
    QCOMPARE(QString::fromStdString(next.recent().entries()[2].labels), QString::fromStdString(b));
    // A list spoiled between runs: reported, empty, and written anew by the next open.
    { std::ofstream(list) << "{\"bsr_viewer_recent\": 1, \"recent\": [tru"; }
    Controller spoiled(vtk::VtkMethod::RaycastCpu, false, list);
    QVERIFY(spoiled.recent().entries().empty());
    QCOMPARE(QString::fromStdString(spoiled.open(scene(b), std::nullopt)), QString());
    app::RecentFiles reread(list);
    reread.load();
    QCOMPARE(static_cast<int>(reread.entries().size()), 1);
  }
};

}  // namespace bsr::gui

QTEST_MAIN(bsr::gui::ControllerTest)
#include "controller_test.moc"
