#include "vtkPBVRRepresentation.h"

#include "vtkCompositeDataSet.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkObjectFactory.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPVRenderView.h"
#include "vtkPolyData.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

vtkStandardNewMacro(vtkPBVRRepresentation);

vtkPBVRRepresentation::vtkPBVRRepresentation()
{
  this->Mapper = vtkPBVRParticleMapper::New();
  this->Volume = vtkVolume::New();
  this->Volume->SetMapper(this->Mapper);
  vtkMath::UninitializeBounds(this->DataBounds);
}

vtkPBVRRepresentation::~vtkPBVRRepresentation()
{
  this->Volume->Delete();
  this->Mapper->Delete();
}

int vtkPBVRRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkPBVRRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  // The view moves a multiblock on every process, whatever this one holds
  // (a ParaView client holds no data, the server ranks hold the particles):
  // the data type must agree everywhere, or client and server disagree on
  // what is delivered.
  auto particles = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  vtkDataObject* input = inputVector[0]->GetNumberOfInformationObjects() == 1
    ? vtkDataObject::GetData(inputVector[0], 0)
    : nullptr;
  if (vtkDataSet::SafeDownCast(input) || vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkDataObject> copy;
    copy.TakeReference(input->NewInstance());
    copy->ShallowCopy(input);
    particles->SetBlock(0, copy);
    if (auto ds = vtkDataSet::SafeDownCast(input))
      ds->GetBounds(this->DataBounds);
    else
      vtkCompositeDataSet::SafeDownCast(input)->GetBounds(this->DataBounds);
  }
  this->Particles = particles;
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

int vtkPBVRRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
    return 0;
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    vtkPVRenderView::SetPiece(inInfo, this, this->Particles);
    // Every rendering rank gets every particle: each then averages the same
    // passes, depth-tested against its own opaque geometry, and writes the
    // hits' mean depth, so depth compositing keeps the rank with the nearest
    // surface (averaging each rank's own particles and then compositing is
    // wrong; the README says where ties remain).
    vtkPVRenderView::SetDeliverToAllProcesses(inInfo, this, true);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, this->Volume->GetMatrix());
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    this->Mapper->SetInputConnection(vtkPVRenderView::GetPieceProducer(inInfo, this));
  }
  return 1;
}

vtkDataObject* vtkPBVRRepresentation::GetRenderedDataObject(int)
{
  return this->Particles;
}

bool vtkPBVRRepresentation::AddToView(vtkView* view)
{
  auto rview = vtkPVRenderView::SafeDownCast(view);
  if (!rview)
    return false;
  rview->GetRenderer()->AddVolume(this->Volume);
  rview->RegisterPropForHardwareSelection(this, this->Volume);
  return this->Superclass::AddToView(view);
}

bool vtkPBVRRepresentation::RemoveFromView(vtkView* view)
{
  auto rview = vtkPVRenderView::SafeDownCast(view);
  if (!rview)
    return false;
  rview->GetRenderer()->RemoveVolume(this->Volume);
  rview->UnRegisterPropForHardwareSelection(this, this->Volume);
  return this->Superclass::RemoveFromView(view);
}

void vtkPBVRRepresentation::SetVisibility(bool val)
{
  this->Superclass::SetVisibility(val);
  this->Volume->SetVisibility(val ? 1 : 0);
}

void vtkPBVRRepresentation::SetRepeatLevel(int v)
{
  this->Mapper->SetRepeatLevel(v);
}

void vtkPBVRRepresentation::SetInteractiveRepeatLevel(int v)
{
  this->Mapper->SetInteractiveRepeatLevel(v);
}

void vtkPBVRRepresentation::SetShading(bool v)
{
  this->Mapper->SetShading(v);
}

void vtkPBVRRepresentation::SetAmbient(double v)
{
  this->Mapper->SetAmbient(v);
}

void vtkPBVRRepresentation::SetDiffuse(double v)
{
  this->Mapper->SetDiffuse(v);
}

void vtkPBVRRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
