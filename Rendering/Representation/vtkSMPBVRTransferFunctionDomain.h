/**
 * @class   vtkSMPBVRTransferFunctionDomain
 * @brief   A proxy group domain whose default is the transfer function of
 *          the array a filter processes.
 *
 * The PBVR filter's LookupTable and OpacityFunction take transfer-function
 * proxies. With this domain they default to the array's own ones, those
 * GetColorTransferFunction(name) / GetOpacityTransferFunction(name) return
 * and the colour map editor edits, so that the filter follows the editor
 * without any setting. In XML (the tag is the class name without "vtkSM"):
 * @verbatim
 * <PBVRTransferFunctionDomain name="groups" function="opacity">
 *   <Group name="piecewise_functions"/>
 *   <RequiredProperties>
 *     <Property name="SelectInputScalars" function="ArraySelection"/>
 *   </RequiredProperties>
 * </PBVRTransferFunctionDomain>
 * @endverbatim
 * function: "color" (a lookup table, the default) or "opacity" (a piecewise
 * function). The required property (by its XML name, not its label) is a
 * SetInputArrayToProcess string property; it must come before this one in
 * the proxy, since ParaView resets properties to their domain defaults in
 * order. The Group elements are vtkSMProxyGroupDomain's: the proxies a GUI
 * picker offers.
 */
#ifndef vtkSMPBVRTransferFunctionDomain_h
#define vtkSMPBVRTransferFunctionDomain_h

#include "PBVRRepresentationModule.h"
#include "vtkSMProxyGroupDomain.h"

class PBVRREPRESENTATION_EXPORT vtkSMPBVRTransferFunctionDomain : public vtkSMProxyGroupDomain
{
public:
  static vtkSMPBVRTransferFunctionDomain* New();
  vtkTypeMacro(vtkSMPBVRTransferFunctionDomain, vtkSMProxyGroupDomain);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The array changed: the default changed with it.
  void Update(vtkSMProperty* requestingProperty) override;

  /// Sets the property to the chosen array's transfer function (created if
  /// the session has none yet). Returns 0, leaving it as it is, when no
  /// array is chosen.
  int SetDefaultValues(vtkSMProperty* prop, bool use_unchecked_values) override;

  /// Which transfer function: Color (a lookup table) or Opacity.
  enum FunctionType
  {
    Color = 0,
    Opacity = 1
  };
  vtkGetMacro(Function, int);

protected:
  vtkSMPBVRTransferFunctionDomain();
  ~vtkSMPBVRTransferFunctionDomain() override;

  /// The groups (vtkSMProxyGroupDomain), then function="color|opacity".
  int ReadXMLAttributes(vtkSMProperty* prop, vtkPVXMLElement* element) override;

  int Function = Color;

private:
  vtkSMPBVRTransferFunctionDomain(const vtkSMPBVRTransferFunctionDomain&) = delete;
  void operator=(const vtkSMPBVRTransferFunctionDomain&) = delete;
};

#endif
