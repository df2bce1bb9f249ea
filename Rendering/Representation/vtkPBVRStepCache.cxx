#include "vtkPBVRStepCache.h"

#include "vtkDataObject.h"
#include "vtkPBVRLeaves.h"
#include "vtkPolyData.h"

#include <algorithm>

void vtkPBVRStepCache::SetBudget(double bytes)
{
  this->Budget = std::max(0.0, bytes);
  this->FitBudget();
}

const vtkPBVRStepCache::Step* vtkPBVRStepCache::Find(double time)
{
  auto it = this->Steps.find(time);
  if (it == this->Steps.end())
    return nullptr;
  it->second.LastUse = ++this->Clock;
  return &it->second;
}

void vtkPBVRStepCache::Keep(double time, Step step)
{
  step.Bytes = 0.0;
  for (vtkPolyData* leaf : vtkPBVRLeaves<vtkPolyData>(step.Sampled))
    step.Bytes += 1024.0 * static_cast<double>(leaf->GetActualMemorySize());
  step.LastUse = ++this->Clock;
  this->Steps.erase(time);
  if (step.Bytes > this->Budget)
    return;
  this->Steps[time] = std::move(step);
  this->FitBudget();
}

double vtkPBVRStepCache::Bytes() const
{
  double bytes = 0.0;
  for (const auto& kept : this->Steps)
    bytes += kept.second.Bytes;
  return bytes;
}

void vtkPBVRStepCache::FitBudget()
{
  while (!this->Steps.empty() && this->Bytes() > this->Budget)
  {
    auto oldest = std::min_element(this->Steps.begin(), this->Steps.end(),
      [](const auto& a, const auto& b) { return a.second.LastUse < b.second.LastUse; });
    this->Steps.erase(oldest);
  }
}
