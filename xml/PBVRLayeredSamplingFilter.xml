<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PBVRLayeredSampling" class="vtkPBVRLayeredSamplingFilter" label="PBVR Layered Sampling">
      <Documentation short_help="Turn an unstructured grid into the opaque particles of particle-based volume rendering."
                     long_help="Particle-based volume rendering: samples every 3D cell of an unstructured grid (or of every block of a composite dataset, each block an independent sub-volume) into opaque particles whose density follows the opacity transfer function, with layered sampling (Sakamoto et al.), exact sampling, the previous technique or Metropolis sampling.">
Particles are opaque squares of side l = D / ImageResolution (D the diagonal of the input's bounds); their density is -ln(1 - opacity) / (unit distance * l^2), the emission-absorption model of ParaView's volume mappers. Non-tetrahedral 3D cells are split into linear tetrahedra; 0D, 1D and 2D cells are skipped. The output holds the particles sorted by ensemble pass, their Colors from the lookup table, optional Normals, and field data recording how they were made.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
          <DataType value="vtkDataObjectTree"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any"/>
        <Documentation>An unstructured grid, or a multiblock or partitioned dataset of them.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point or cell array to render. Point values are interpolated linearly in each tetrahedron; cell values are constant per cell. Vector arrays are sampled by magnitude (see Vector Component).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="SamplingMethod" label="Sampling Method" command="SetSamplingMethod"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Layered"/>
          <Entry value="1" text="Exact"/>
          <Entry value="2" text="Previous"/>
          <Entry value="3" text="Metropolis"/>
          <Entry value="4" text="Layered (paper)"/>
        </EnumerationDomain>
        <Documentation>Layered: layered sampling (pre-generated particles) with a random shift of the pre-generated box per cell and pass, so that the passes are independent, and a box that covers the data's range. Layered (paper): the paper's layered sampling exactly (every pass picks from the same pre-generated particles; data beyond the opacity function's range get none). Exact: the analytic count and exact placement (no misses, fastest). Previous: the count from the density at the cell's mean value, uniform placement (misses narrow opacity peaks). Metropolis: the previous count, Metropolis placement.</Documentation>
      </IntVectorProperty>
      <ProxyProperty name="OpacityFunction" label="Opacity Function" command="SetOpacityFunction"
                     panel_widget="texture_selector" null_on_empty="1">
        <PBVRTransferFunctionDomain name="groups" function="opacity">
          <Group name="piecewise_functions"/>
          <RequiredProperties>
            <Property name="SelectInputScalars" function="ArraySelection"/>
          </RequiredProperties>
        </PBVRTransferFunctionDomain>
        <Hints>
          <TextureSelectorWidget can_load_new="0"/>
        </Hints>
        <Documentation>The opacity transfer function; its range is the scalar range of the transfer function. Default: the Scalars array's own, GetOpacityTransferFunction(name), the one the color map editor edits (in the GUI, pick another opacity function, e.g. "density.PiecewiseFunction", from the list). Editing it re-executes the filter. None: ParaView's default, a ramp from 0 to 1 over the array's range.</Documentation>
      </ProxyProperty>
      <ProxyProperty name="LookupTable" label="Lookup Table" command="SetLookupTable"
                     panel_widget="texture_selector" null_on_empty="1">
        <PBVRTransferFunctionDomain name="groups" function="color">
          <Group name="lookup_tables"/>
          <RequiredProperties>
            <Property name="SelectInputScalars" function="ArraySelection"/>
          </RequiredProperties>
        </PBVRTransferFunctionDomain>
        <Hints>
          <TextureSelectorWidget can_load_new="0"/>
        </Hints>
        <Documentation>The colour transfer function of the particles' Colors. Default: the Scalars array's own, GetColorTransferFunction(name), the one the color map editor edits (in the GUI, pick another from the list). None: white particles.</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance" label="Scalar Opacity Unit Distance"
                            command="SetScalarOpacityUnitDistance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The length of a ray segment whose opacity is the transfer function's value, as in ParaView's volume representation. 0: ParaView's default, the diagonal of the bounds over the cube root of the number of cells.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ImageResolution" label="Image Resolution" command="SetImageResolution"
                         number_of_elements="1" default_values="512">
        <IntRangeDomain name="range" min="1" max="16384"/>
        <Documentation>P: the particle side is the diagonal of the bounds over P, about one pixel of a P-pixel-high view of the whole input. The particle count grows with P squared: raise it only to render larger or closer.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RepeatLevel" label="Repeat Level" command="SetRepeatLevel"
                         number_of_elements="1" default_values="144">
        <IntRangeDomain name="range" min="1" max="65535"/>
        <Documentation>R, the number of independent particle sets (ensemble passes) averaged into the image. The particle count grows with R.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Delta" label="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0.0009765625" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Layered sampling: cells whose scalar range is below Delta (in units of the transfer function's range) take single-point integration.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PregeneratedParticles" label="Pregenerated Particles"
                         command="SetPregeneratedParticles" number_of_elements="1" default_values="100000"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="100000000"/>
        <Documentation>Layered sampling: N, the particles pre-generated in the regular box. The count error falls as N^-1/2; the time grows with N.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <Documentation>The seed of every random draw. The particles depend on the seed and the cells alone, not on the thread count or the order of the cells.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DensityTableResolution" label="Density Table Resolution"
                         command="SetDensityTableResolution" number_of_elements="1" default_values="256"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Uniform intervals of the density table, which also has a knot at every opacity control point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="4096"/>
        <Documentation>OpenMP threads for sampling; 0 uses all cores.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeNormals" label="Compute Normals" command="SetComputeNormals"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Output float Normals (minus the scalar gradient), for shading: 12 more bytes per particle.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="MaximumNumberOfParticles" label="Maximum Number Of Particles"
                            command="SetMaximumNumberOfParticles" number_of_elements="1"
                            default_values="200000000" panel_visibility="advanced">
        <Documentation>A memory guard: a block that would make more particles fails with an error giving the count, and no output is made.</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="ParticleBudget" label="Particle Budget"
                            command="SetParticleBudget" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <Documentation>At most about this many particles (all blocks and ranks): when the expected count at the Repeat Level is above it, R is lowered to fit, with a warning. 0: no budget.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="MapColors" label="Map Colors" command="SetMapColors"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Output uint8 Colors from the Lookup Table (3 bytes per particle); the PBVR representation colours the particles' scalar at draw time and does not need them.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="VectorComponent" label="Vector Component" command="SetVectorComponent"
                         number_of_elements="1" default_values="-1" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Magnitude"/>
          <Entry value="0" text="X"/>
          <Entry value="1" text="Y"/>
          <Entry value="2" text="Z"/>
        </EnumerationDomain>
        <Documentation>For a vector array: its magnitude, or one component.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="PBVR"/>
        <!-- Shown as PBVR (the representation type of xml/PBVRRepresentation.xml), not Surface. -->
        <RepresentationType view="RenderView" type="PBVR"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
