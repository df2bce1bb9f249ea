/* The particles' contract: the names of the arrays that the PBVR filter
 * writes on its vtkPolyData output and that the mapper, the gather, the
 * parallel choice and the representation read, with typed readers. Every
 * such name is spelt here and nowhere else; the meaning of each is in
 * docs/filter.md ("Output").
 *
 * Point data: each particle's scalar under the sampled array's own name
 * (the active scalars), Colors, Normals and, with several processes,
 * Pass and Level. Field data: one array each, one tuple unless said. */
#ifndef vtkPBVRParticleFields_h
#define vtkPBVRParticleFields_h

#include "vtkAbstractArray.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"

#include <vector>

namespace vtkPBVRParticleFields
{
/* Point data. */
constexpr const char* Colors = "Colors";   /* uint8 RGB from the lookup table */
constexpr const char* Normals = "Normals"; /* float32, -gradient / |gradient| */
constexpr const char* Pass = "PBVRPass";   /* uint16, each particle's pass (several processes) */
constexpr const char* Level = "PBVRLevel"; /* uint8, each particle's level (several processes, sized) */

/* Field data. */
constexpr const char* Method = "PBVRMethod";                 /* string: the method's label */
constexpr const char* ParticleSide = "PBVRParticleSide";     /* l, or the coarsest level's side */
constexpr const char* LevelSides = "PBVRLevelSides";         /* K sides, coarsest first (sized) */
constexpr const char* CellCounts = "PBVRCellCounts";         /* tets, culled by the TF, outside the view */
constexpr const char* UnitDistance = "PBVRUnitDistance";     /* u */
constexpr const char* ScalarRange = "PBVRScalarRange";       /* the TF's range */
constexpr const char* DensityKnots = "PBVRDensityKnots";     /* ρ's knots, s normalised */
constexpr const char* DensityValues = "PBVRDensityValues";   /* ρ at the knots */
constexpr const char* ExpectedCount = "PBVRExpectedCount";   /* Σ R n */
constexpr const char* GeneratedCount = "PBVRGeneratedCount"; /* the particles made */
constexpr const char* Delta = "PBVRDelta";                   /* δ */
constexpr const char* Seconds = "PBVRSeconds";               /* conversion, sampling, packing */
constexpr const char* RepeatLevel = "PBVRRepeatLevel";       /* int: R used */
constexpr const char* RequestedRepeatLevel = "PBVRRequestedRepeatLevel"; /* int: R asked for */
constexpr const char* MeshReused = "PBVRMeshReused";         /* int: 1 the kept mesh served */
constexpr const char* MeshStructureKept = "PBVRMeshStructureKept"; /* int: 1 its structure, arrays re-read */
constexpr const char* BudgetCount = "PBVRBudgetCount"; /* int: how the budget counted: 1 the cell
                                                          hierarchy, 0 Exact's counting pass, -1 no budget */
constexpr const char* Seed = "PBVRSeed";                     /* int */
constexpr const char* PregeneratedParticles = "PBVRPregeneratedParticles"; /* int: N (Layered) */
constexpr const char* PassOffsets = "PBVRPassOffsets"; /* vtkIdType: K R + 1, by level then pass */

/* The numeric field-data array `name` of `d`; nullptr when it has none. */
inline vtkDataArray* Find(vtkDataObject* d, const char* name)
{
  return d ? vtkDataArray::SafeDownCast(d->GetFieldData()->GetAbstractArray(name)) : nullptr;
}

/* Its first value, or `fallback` when it is absent or empty. */
inline double Value(vtkDataObject* d, const char* name, double fallback)
{
  vtkDataArray* a = Find(d, name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetTuple1(0) : fallback;
}

/* All its values (first components); empty when it is absent. */
inline std::vector<double> Values(vtkDataObject* d, const char* name)
{
  std::vector<double> v;
  vtkDataArray* a = Find(d, name);
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
    v.push_back(a->GetTuple1(i));
  return v;
}

/* The repeat level R the particles were made with; `fallback` without it. */
inline int RepeatLevelOf(vtkDataObject* d, int fallback)
{
  return static_cast<int>(Value(d, RepeatLevel, fallback));
}

/* The sides to draw: the levels' (LevelSides), else the one ParticleSide;
 * empty without either. */
inline std::vector<double> SidesOf(vtkDataObject* d)
{
  std::vector<double> sides = Values(d, LevelSides);
  return sides.empty() ? Values(d, ParticleSide) : sides;
}

/* The pass offsets, or nullptr when there are none of vtkIdType. */
inline vtkIdTypeArray* PassOffsetsOf(vtkDataObject* d)
{
  return d ? vtkIdTypeArray::SafeDownCast(d->GetFieldData()->GetAbstractArray(PassOffsets)) : nullptr;
}
}

#endif
