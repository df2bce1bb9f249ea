/**
 * @class   vtkPBVRRepresentation
 * @brief   ParaView's "PBVR" representation: the particles of the PBVR
 *          Layered Sampling filter, rendered by vtkPBVRParticleMapper.
 *
 * Takes the filter's output (vtkPolyData, or a composite dataset of them),
 * hands it to the view like a geometry representation, and renders it with
 * a vtkVolume whose mapper averages the particle passes. RepeatLevel,
 * InteractiveRepeatLevel, Shading, Ambient and Diffuse are the mapper's.
 */
#ifndef vtkPBVRRepresentation_h
#define vtkPBVRRepresentation_h

#include "PBVRRepresentationModule.h"
#include "vtkPVDataRepresentation.h"
#include "vtkSmartPointer.h"

class vtkPBVRParticleMapper;
class vtkPolyData;
class vtkVolume;

class PBVRREPRESENTATION_EXPORT vtkPBVRRepresentation : public vtkPVDataRepresentation
{
public:
  static vtkPBVRRepresentation* New();
  vtkTypeMacro(vtkPBVRRepresentation, vtkPVDataRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;
  void SetVisibility(bool val) override;
  vtkDataObject* GetRenderedDataObject(int port) override;

  void SetRepeatLevel(int);
  void SetInteractiveRepeatLevel(int);
  void SetShading(bool);
  void SetAmbient(double);
  void SetDiffuse(double);
  vtkPBVRParticleMapper* GetMapper() { return this->Mapper; }

protected:
  vtkPBVRRepresentation();
  ~vtkPBVRRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

  vtkPBVRParticleMapper* Mapper;
  vtkVolume* Volume;
  vtkSmartPointer<vtkDataObject> Particles;
  vtkSmartPointer<vtkPolyData> Gathered; /* every rank's particles, with several ranks */
  double DataBounds[6];

private:
  vtkPBVRRepresentation(const vtkPBVRRepresentation&) = delete;
  void operator=(const vtkPBVRRepresentation&) = delete;
};

#endif
