/**
 * @class   vtkSMPBVRRepresentationProxy
 * @brief   The PBVR representation's proxy: a representation proxy whose
 *          separate-opacity-array properties are passed on to its sibling
 *          Volume subproxy.
 *
 * Beside Volume (PBVRVolumeExtension.xml.in) the PBVR subproxy shares the
 * Volume subproxy's properties, a one-way link from Volume to PBVR, as
 * ParaView shares a representation's properties between its subproxies.
 * UseSeparateOpacityArray, OpacityArrayName and OpacityComponent are the
 * exception: PBVR exposes its own, so that the panel shows them for PBVR
 * (ParaView shows Volume's for Volume only), and this proxy links each of
 * them back to the Volume subproxy's property of the same name, so that a
 * value set on either reaches both and Volume keeps working as it does
 * without the plugin. In XML the tag is the class name without "vtkSM":
 * @verbatim
 * <PBVRRepresentationProxy name="PBVRRepresentation" class="vtkPBVRRepresentation" ...>
 * @endverbatim
 */
#ifndef vtkSMPBVRRepresentationProxy_h
#define vtkSMPBVRRepresentationProxy_h

#include "PBVRRepresentationModule.h"
#include "vtkSMRepresentationProxy.h"

#include <vector>

class vtkSMPropertyLink;

class PBVRREPRESENTATION_EXPORT vtkSMPBVRRepresentationProxy : public vtkSMRepresentationProxy
{
public:
  static vtkSMPBVRRepresentationProxy* New();
  vtkTypeMacro(vtkSMPBVRRepresentationProxy, vtkSMRepresentationProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkSMPBVRRepresentationProxy();
  ~vtkSMPBVRRepresentationProxy() override;

  /// Links the properties once the parent's subproxies all exist.
  void CreateVTKObjects() override;

private:
  vtkSMPBVRRepresentationProxy(const vtkSMPBVRRepresentationProxy&) = delete;
  void operator=(const vtkSMPBVRRepresentationProxy&) = delete;

  std::vector<vtkSMPropertyLink*> ToVolume; /* one link a property */
};

#endif
