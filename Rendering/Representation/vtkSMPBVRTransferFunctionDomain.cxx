#include "vtkSMPBVRTransferFunctionDomain.h"

#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVXMLElement.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxyProperty.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMTransferFunctionManager.h"

#include <cstring>

vtkStandardNewMacro(vtkSMPBVRTransferFunctionDomain);

vtkSMPBVRTransferFunctionDomain::vtkSMPBVRTransferFunctionDomain() = default;
vtkSMPBVRTransferFunctionDomain::~vtkSMPBVRTransferFunctionDomain() = default;

int vtkSMPBVRTransferFunctionDomain::ReadXMLAttributes(
  vtkSMProperty* prop, vtkPVXMLElement* element)
{
  if (!this->Superclass::ReadXMLAttributes(prop, element))
    return 0;
  const char* function = element->GetAttribute("function");
  if (!function || std::strcmp(function, "color") == 0)
    this->Function = Color;
  else if (std::strcmp(function, "opacity") == 0)
    this->Function = Opacity;
  else
  {
    vtkErrorMacro("function must be \"color\" or \"opacity\", not \"" << function << "\".");
    return 0;
  }
  return 1;
}

void vtkSMPBVRTransferFunctionDomain::Update(vtkSMProperty*)
{
  // Called when the array selection changes (ParaView observes the required
  // properties for us): the proxies offered are the same, the default is not.
  this->DomainModified();
}

int vtkSMPBVRTransferFunctionDomain::SetDefaultValues(
  vtkSMProperty* prop, bool use_unchecked_values)
{
  vtkSMProxyProperty* pp = vtkSMProxyProperty::SafeDownCast(prop);
  vtkSMProperty* arrays = this->GetRequiredProperty("ArraySelection");
  vtkSMSessionProxyManager* pxm = this->GetSessionProxyManager();
  if (!pp || !arrays || !pxm)
    return 0;

  // The array name: the 5th element of SetInputArrayToProcess's values.
  vtkSMPropertyHelper arrayHelper(arrays, /*quiet=*/true);
  arrayHelper.SetUseUnchecked(use_unchecked_values);
  const char* name = arrayHelper.GetInputArrayNameToProcess();
  if (!name || !*name)
    return 0;

  // The session's function for that array, as the colour map editor and
  // paraview.simple's Get*TransferFunction find (or make) it.
  vtkNew<vtkSMTransferFunctionManager> manager;
  vtkSMProxy* function = this->Function == Opacity
    ? manager->GetOpacityTransferFunction(name, pxm)
    : manager->GetColorTransferFunction(name, pxm);
  if (!function)
    return 0;

  vtkSMPropertyHelper helper(pp);
  helper.SetUseUnchecked(use_unchecked_values);
  helper.Set(function);
  return 1;
}

void vtkSMPBVRTransferFunctionDomain::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Function: " << (this->Function == Opacity ? "opacity" : "color") << "\n";
}
