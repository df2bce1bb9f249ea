// The PBVR representation's progressive passes in ParaView's progress bar
// (the GUI's status bar): while a visible PBVR representation refines its
// still picture, the bar shows its passes drawn, the noise left and how far
// that is from the Noise Target; when every refinement has finished, the
// bar is handed back. Loaded by the GUI only (an auto-start of the plugin).
#ifndef pqPBVRRefinementProgress_h
#define pqPBVRRefinementProgress_h

#include <QObject>
#include <QPointer>
#include <QString>
#include <QTimer>

class pqView;
class pqProgressWidget;
class vtkEventQtSlotConnect;

class pqPBVRRefinementProgress : public QObject
{
  Q_OBJECT

public:
  pqPBVRRefinementProgress(QObject* parent = nullptr);
  ~pqPBVRRefinementProgress() override;

  void onStartup();
  void onShutdown();

  /* What the bar shows for a refinement: its text (the widget adds the
   * percentage) and the percentage, from the passes drawn, the noise left,
   * the target and the most passes. */
  static QString Message(int passes, double noise, double target);
  static int Percent(int passes, double noise, double target, int most);

private Q_SLOTS:
  void watchView(pqView* view);
  void frameDrawn();
  void showRefinement();

private:
  vtkEventQtSlotConnect* Frames;
  QTimer Pending;
  QPointer<pqProgressWidget> Bar;
  bool Showing = false;

  Q_DISABLE_COPY(pqPBVRRefinementProgress)
};

#endif
