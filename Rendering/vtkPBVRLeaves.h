/* The data sets of type T in an input: the input itself, or its composite's
 * leaves of that type (the grids a representation samples, the particle
 * blocks it gathers). */
#ifndef vtkPBVRLeaves_h
#define vtkPBVRLeaves_h

#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkSmartPointer.h"

#include <vector>

template <class T>
std::vector<T*> vtkPBVRLeaves(vtkDataObject* input)
{
  std::vector<T*> leaves;
  if (auto leaf = T::SafeDownCast(input))
    leaves.push_back(leaf);
  else if (auto cd = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it = vtk::TakeSmartPointer(cd->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto leaf = T::SafeDownCast(it->GetCurrentDataObject()))
        leaves.push_back(leaf);
  }
  return leaves;
}

#endif
