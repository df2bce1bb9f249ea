#include "pqPBVRRefinementProgress.h"

#include "pqApplicationCore.h"
#include "pqCoreUtilities.h"
#include "pqProgressWidget.h"
#include "pqRepresentation.h"
#include "pqServerManagerModel.h"
#include "pqView.h"
#include "vtkCommand.h"
#include "vtkEventQtSlotConnect.h"
#include "vtkRenderer.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMRenderViewProxy.h"

#include <QFile>
#include <QLabel>
#include <QTextStream>

#include <algorithm>
#include <cmath>

pqPBVRRefinementProgress::pqPBVRRefinementProgress(QObject* parent)
  : QObject(parent)
  , Frames(vtkEventQtSlotConnect::New())
{
  this->Pending.setSingleShot(true);
  this->Pending.setInterval(0);
  connect(&this->Pending, &QTimer::timeout, this, &pqPBVRRefinementProgress::showRefinement);
}

pqPBVRRefinementProgress::~pqPBVRRefinementProgress()
{
  this->Frames->Delete();
}

void pqPBVRRefinementProgress::onStartup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  connect(model, &pqServerManagerModel::viewAdded, this, &pqPBVRRefinementProgress::watchView);
  for (pqView* view : model->findItems<pqView*>())
    this->watchView(view);
}

void pqPBVRRefinementProgress::onShutdown()
{
  this->Frames->Disconnect();
}

/* The view's renderer: its end is where the representation starts its
 * next step's timer, after this observer (added with the view). */
void pqPBVRRefinementProgress::watchView(pqView* view)
{
  auto* proxy = view ? vtkSMRenderViewProxy::SafeDownCast(view->getViewProxy()) : nullptr;
  if (proxy && proxy->GetRenderer())
    this->Frames->Connect(proxy->GetRenderer(), vtkCommand::EndEvent, this, SLOT(frameDrawn()));
}

/* At the renderer's end, inside the render: a timer of no delay reads the
 * properties and paints the bar once the frame is over (a paint inside a
 * render would move OpenGL's state under VTK), before the one-shot timer
 * of the next refinement step (started after it, with a longer delay). */
void pqPBVRRefinementProgress::frameDrawn()
{
  if (!this->Pending.isActive())
    this->Pending.start();
}

QString pqPBVRRefinementProgress::Message(int passes, double noise, double target)
{
  return QString("PBVR: %1 passes, noise %2 levels (target %3)")
    .arg(passes)
    .arg(noise, 0, 'f', 2)
    .arg(target, 0, 'g', 3);
}

/* The noise falls as 1/sqrt(R): the target is reached near R (noise /
 * target)^2 passes, or at the most passes; below 100 until it is. */
int pqPBVRRefinementProgress::Percent(int passes, double noise, double target, int most)
{
  if (passes <= 0 || !(target > 0.0))
    return 0;
  double needed = passes * (noise / target) * (noise / target);
  needed = std::min(std::max(needed, static_cast<double>(passes)), static_cast<double>(most));
  return std::min(99, static_cast<int>(std::floor(100.0 * passes / needed)));
}

/* The visible PBVR representations that refine: the bar shows the one
 * furthest from finished; none, and it is handed back. */
void pqPBVRRefinementProgress::showRefinement()
{
  bool refining = false;
  int percent = 100;
  QString message;
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  for (pqRepresentation* r : model->findItems<pqRepresentation*>())
  {
    vtkSMProxy* p = r->getProxy();
    if (!r->isVisible() || !p->GetProperty("Refining") || !p->GetProperty("Representation") ||
      QString(vtkSMPropertyHelper(p, "Representation").GetAsString()) != "PBVR")
      continue;
    p->UpdatePropertyInformation();
    if (vtkSMPropertyHelper(p, "Refining").GetAsInt() == 0)
      continue;
    const int passes = vtkSMPropertyHelper(p, "DrawnPasses").GetAsInt();
    const double noise = vtkSMPropertyHelper(p, "NoiseLeft").GetAsDouble();
    const double target = vtkSMPropertyHelper(p, "NoiseTarget").GetAsDouble();
    const int most = vtkSMPropertyHelper(p, "RepeatLevel").GetAsInt();
    const int here = Percent(passes, noise, target, most);
    if (!refining || here < percent)
    {
      percent = here;
      message = Message(passes, noise, target);
    }
    refining = true;
  }
  if (!this->Bar)
    this->Bar = pqCoreUtilities::mainWidget()
      ? pqCoreUtilities::mainWidget()->findChild<pqProgressWidget*>()
      : nullptr;
  if (!this->Bar || (!refining && !this->Showing))
    return;
  /* Enabled again at each frame: ParaView's own progress disables the bar
   * when it ends. */
  this->Bar->enableProgress(refining);
  this->Showing = refining;
  if (refining)
    this->Bar->setProgress(message, percent);
  /* For the GUI's tests: what the bar's label now holds. */
  const QString log = qEnvironmentVariable("PBVR_PROGRESS_LOG");
  QLabel* label = this->Bar->findChild<QLabel*>("ProgressBar");
  QFile file(log);
  if (!log.isEmpty() && label && file.open(QIODevice::Append | QIODevice::Text))
    QTextStream(&file) << (refining ? percent : -1) << "\t" << label->text() << "\n";
}
