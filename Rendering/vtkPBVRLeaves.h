/* The data sets of type T in an input: the input itself, or its composite's
 * leaves of that type (the grids a representation samples, the particle
 * blocks the mapper draws and the representation gathers), with or without
 * each one's flat index (0 for the input itself; the selector's composite
 * index). Header-only; the Representation module reads it through its
 * dependency on PBVR::Rendering. */
#ifndef vtkPBVRLeaves_h
#define vtkPBVRLeaves_h

#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkSmartPointer.h"

#include <utility>
#include <vector>

template <class T>
std::vector<std::pair<T*, unsigned int>> vtkPBVRIndexedLeaves(vtkDataObject* input)
{
  std::vector<std::pair<T*, unsigned int>> leaves;
  if (auto leaf = T::SafeDownCast(input))
    leaves.emplace_back(leaf, 0u);
  else if (auto cd = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(cd->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto leaf = T::SafeDownCast(it->GetCurrentDataObject()))
        leaves.emplace_back(leaf, it->GetCurrentFlatIndex());
  }
  return leaves;
}

template <class T>
std::vector<T*> vtkPBVRLeaves(vtkDataObject* input)
{
  std::vector<T*> leaves;
  for (const auto& leaf : vtkPBVRIndexedLeaves<T>(input))
    leaves.push_back(leaf.first);
  return leaves;
}

#endif
