#include "vtkSMPBVRRepresentationProxy.h"

#include "vtkObjectFactory.h"
#include "vtkSMPropertyLink.h"

vtkStandardNewMacro(vtkSMPBVRRepresentationProxy);

vtkSMPBVRRepresentationProxy::vtkSMPBVRRepresentationProxy() = default;

vtkSMPBVRRepresentationProxy::~vtkSMPBVRRepresentationProxy()
{
  for (vtkSMPropertyLink* link : this->ToVolume)
    link->Delete();
}

void vtkSMPBVRRepresentationProxy::CreateVTKObjects()
{
  this->Superclass::CreateVTKObjects();
  /* GetSubProxy is protected: called on the parent through a pointer to
   * member named by this class, as C++ allows a subclass. */
  vtkSMProxy* (vtkSMProxy::*subProxy)(const char*) = &vtkSMPBVRRepresentationProxy::GetSubProxy;
  vtkSMProxy* parent = this->GetParentProxy();
  vtkSMProxy* volume = parent ? (parent->*subProxy)("VolumeRepresentation") : nullptr;
  if (!volume || !this->ToVolume.empty())
    return;
  /* The other way round, Volume to PBVR, is the ShareProperties link. */
  for (const char* name : { "UseSeparateOpacityArray", "OpacityArrayName", "OpacityComponent" })
    if (this->GetProperty(name) && volume->GetProperty(name))
    {
      vtkSMPropertyLink* link = vtkSMPropertyLink::New();
      link->AddLinkedProperty(this, name, vtkSMLink::INPUT);
      link->AddLinkedProperty(volume, name, vtkSMLink::OUTPUT);
      this->ToVolume.push_back(link);
    }
}

void vtkSMPBVRRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Properties linked to the Volume subproxy: " << this->ToVolume.size() << "\n";
}
