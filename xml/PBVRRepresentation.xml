<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="PBVRRepresentation" class="vtkPBVRRepresentation"
                         processes="client|renderserver|dataserver">
      <Documentation short_help="Particle-based volume rendering of unstructured grids.">
        Particle-based volume rendering: the grid is sampled into opaque particles whose density follows the opacity function, and the mean of the ensemble passes is shown, with no visibility sorting. Colour edits redraw; opacity edits sample again. On the particles of the PBVR filter it draws them as they are.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkPolyData"/>
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array_any"/>
        <Documentation>An unstructured grid to sample, or the particles of the PBVR filter.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Visibility of the particles.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ColorArrayName" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5" no_custom_default="1">
        <RepresentedArrayListDomain name="array_list" input_domain_name="input_array_any">
          <RequiredProperties>
            <Property function="Input" name="Input"/>
          </RequiredProperties>
        </RepresentedArrayListDomain>
        <Documentation>The array the grid is coloured by: PBVR samples it and colours the particles by it.</Documentation>
      </StringVectorProperty>
      <ProxyProperty name="LookupTable" command="SetLookupTable">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables"/>
        </ProxyGroupDomain>
        <Documentation>The colour map: applied when the particles are drawn (an edit redraws, it does not sample again).</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunction" command="SetScalarOpacityFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>The opacity function: it sets the particle density (an edit samples again).</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance" command="SetScalarOpacityUnitDistance"
                            number_of_elements="1" default_values="0">
        <Documentation>u: the length of ray whose opacity is the opacity function's value, as for Volume; 0 means D / cbrt(cells).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SamplingMethod" label="Sampling Method" command="SetSamplingMethod"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Layered"/>
          <Entry value="1" text="Exact"/>
          <Entry value="2" text="Previous"/>
          <Entry value="3" text="Metropolis"/>
          <Entry value="4" text="Layered (paper)"/>
        </EnumerationDomain>
        <Documentation>The sampler: Exact (the analytic count and exact draws: the fastest and most accurate), Layered (layered sampling with independent passes), Layered (paper) (the paper's layered sampling exactly), Previous (uniform in the cell, count at the centre), Metropolis.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RepeatLevel" label="Repeat Level" command="SetRepeatLevel"
                         number_of_elements="1" default_values="144">
        <IntRangeDomain name="range" min="1" max="65535"/>
        <Documentation>R: ensemble passes sampled and averaged (the noise falls as 1 / sqrt(R)). The Particle Budget may lower it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ImageResolution" label="Image Resolution" command="SetImageResolution"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="16384"/>
        <Documentation>P: the particle side is l = D / P (D the diagonal of the bounds) everywhere. 0 (default): sized by the view, about one pixel at each cell's depth (Sample For View), or without it the view's height in pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SampleForView" label="Sample For View" command="SetSampleForView"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>The view decides what is sampled: cells outside the view (widened by the View Margin) are left out and the particles are sized to about one pixel at each cell's depth, so a zoom brings detail, not bigger squares, and keeps the brightness. Before a still frame the grid is sampled again when the camera needs it; frames while the camera moves draw the particles there are. Off: the whole grid, l = D / P.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ViewMargin" label="View Margin" command="SetViewMargin"
                            number_of_elements="1" default_values="0.25" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="4"/>
        <Documentation>The region sampled is the view widened by this fraction of its half width and height on each side: pans within it reuse the particles.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ResampleFactor" label="Resample Factor" command="SetResampleFactor"
                            number_of_elements="1" default_values="2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="100"/>
        <Documentation>The grid is sampled again when a particle in view would be drawn larger than this many pixels, or every one smaller than its inverse, or when cells enter the view.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ParticleBudget" label="Particle Budget" command="SetParticleBudget"
                            number_of_elements="1" default_values="4000000">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>At most about this many particles (all passes, all ranks): when the expected count at the Repeat Level is above it, R is lowered to fit, with a warning. 0: no budget.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Delta" label="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0.0009765625" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Layered: cells whose values span less than Delta (normalised units) take single-point integration.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PregeneratedParticles" label="Pregenerated Particles"
                         command="SetPregeneratedParticles" number_of_elements="1" default_values="100000"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="100000000"/>
        <Documentation>Layered: N, the pre-generated particles.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <Documentation>The seed of every random draw: the same seed gives the same particles.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="StillRepeatLevel" label="Still Repeat Level" command="SetStillRepeatLevel"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="65535"/>
        <Documentation>Ensemble passes drawn in a still frame, at most the repeat level the particles were sampled with; 0 draws all of them.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InteractiveRepeatLevel" label="Interactive Repeat Level"
                         command="SetInteractiveRepeatLevel" number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="65535"/>
        <Documentation>Ensemble passes drawn while the camera moves; 0 draws a sixteenth of them (at least one).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Shading" label="Shading" command="SetShading"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Lambert shading with the particles' normals (the gradient); without normals the colours are drawn unshaded.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LambertAmbient" label="Lambert Ambient" command="SetAmbient"
                            number_of_elements="1" default_values="0.3" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Ambient coefficient: colour * (ambient + diffuse * |N . L|), with a headlight L.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LambertDiffuse" label="Lambert Diffuse" command="SetDiffuse"
                            number_of_elements="1" default_values="0.7" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Diffuse coefficient of the Lambert shading.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RenderPath" label="Render Path" command="SetRenderPath"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="1" text="OpenGL"/>
          <Entry value="2" text="CPU"/>
        </EnumerationDomain>
        <Documentation>What draws the passes (the same picture either way). Automatic: the environment variable PBVR_RENDER_PATH (auto, gl or cpu) when it is set, otherwise the CPU under a software OpenGL such as Mesa's llvmpipe (10 or more times faster there) and OpenGL on a GPU.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ParallelRendering" label="Parallel Rendering" command="SetParallelRendering"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="1" text="Gather"/>
          <Entry value="2" text="Composite"/>
        </EnumerationDomain>
        <Documentation>Several ranks (pvbatch, pvserver under MPI): Gather gives every rank every particle and each draws them all; Composite keeps each rank's own and composites their passes by depth, pass by pass, on the CPU. Automatic chooses by a cost model: Composite past the Gather Budget, otherwise whichever costs less over the frames seen between data changes. The same picture either way.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GatherBudget" label="Gather Budget (MiB)" command="SetGatherBudget"
                            number_of_elements="1" default_values="1024" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The most memory a rank gives to every rank's particles under Automatic Parallel Rendering: past it the ranks composite instead of gathering.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LastParallelRendering" command="GetLastParallelRendering" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>What the last data change chose: 0 one rank, 1 gather, 2 composite.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ParticleCount" command="GetParticleCount" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The particles of the last data change, every rank's together.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MostHeldParticles" command="GetMostHeldParticles" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The last frame drawn on the CPU: the most particles a rank held to draw it.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TotalHeldParticles" command="GetTotalHeldParticles" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The last frame drawn on the CPU: the particles all ranks held to draw it, together.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="LastParallelReason" command="GetLastParallelReason" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>Why the last data change gathered or composited, in words.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="LastCompositeBytes" command="GetLastCompositeBytes" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The last frame drawn on the CPU: the most bytes a rank's compositing held beside its particles and sums (0 without compositing).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfSamplings" command="GetNumberOfSamplings" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>How many times the grid was sampled: a colour edit leaves it, an opacity edit adds one.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SampledImageResolution" command="GetSampledImageResolution" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>P of the last sampling.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SampledRepeatLevel" command="GetSampledRepeatLevel" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>R of the last sampling (lower than Repeat Level when the Particle Budget lowered it).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LastRenderSeconds" command="GetLastRenderSeconds" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The wall time of the last frame's particle drawing.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastSamplingSeconds" command="GetLastSamplingSeconds" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The wall time of the last sampling of the grid.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastUploadSeconds" command="GetLastUploadSeconds" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>The part of the last frame spent reading new particles (and, on the OpenGL path, uploading them to the GPU; 0 when they were current).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LastRenderPath" command="GetLastRenderPath" information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>The path of the last frame: 1 OpenGL, 2 CPU (0 before any frame).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LastParticleCount" command="GetLastParticleCount" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>Particles drawn in the last frame.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ParticlePixels" command="GetParticlePixels" information_only="1"
                            number_of_elements="2" default_values="0 0">
        <SimpleDoubleInformationHelper/>
        <Documentation>The last still frame's particle sides in view, smallest and largest, in pixels (0 0 when the view does not decide).</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="LastSamplingReason" command="GetLastSamplingReason" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>Why the grid was last sampled.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="SampledCellFraction" command="GetSampledCellFraction" information_only="1">
        <SimpleDoubleInformationHelper/>
        <Documentation>Of the cells, the fraction the last sampling did not leave out as outside the view.</Documentation>
      </DoubleVectorProperty>
    </RepresentationProxy>

    <Extension name="GeometryRepresentation">
      <RepresentationType subproxy="PBVRRepresentation" text="PBVR"/>
      <SubProxy>
        <Proxy name="PBVRRepresentation" proxygroup="representations" proxyname="PBVRRepresentation"/>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="PBVR Drawing">
            <Property name="StillRepeatLevel"/>
            <Property name="InteractiveRepeatLevel"/>
            <Property name="Shading"/>
            <Property name="LambertAmbient"/>
            <Property name="LambertDiffuse"/>
            <Property name="RenderPath"/>
            <Property name="ParallelRendering"/>
            <Property name="GatherBudget"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Representation" value="PBVR"/>
            </Hints>
          </PropertyGroup>
          <Property name="NumberOfSamplings" panel_visibility="never"/>
          <Property name="SampledImageResolution" panel_visibility="never"/>
          <Property name="SampledRepeatLevel" panel_visibility="never"/>
          <Property name="LastRenderSeconds" panel_visibility="never"/>
          <Property name="LastParticleCount" panel_visibility="never"/>
          <Property name="LastUploadSeconds" panel_visibility="never"/>
          <Property name="LastRenderPath" panel_visibility="never"/>
          <Property name="LastParallelRendering" panel_visibility="never"/>
          <Property name="MostHeldParticles" panel_visibility="never"/>
          <Property name="TotalHeldParticles" panel_visibility="never"/>
          <Property name="LastParallelReason" panel_visibility="never"/>
          <Property name="ParticleCount" panel_visibility="never"/>
          <Property name="LastCompositeBytes" panel_visibility="never"/>
          <Property name="LastSamplingSeconds" panel_visibility="never"/>
          <Property name="ParticlePixels" panel_visibility="never"/>
          <Property name="LastSamplingReason" panel_visibility="never"/>
          <Property name="SampledCellFraction" panel_visibility="never"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="PBVRRepresentation" text="PBVR"/>
      <SubProxy>
        <Proxy name="PBVRRepresentation" proxygroup="representations" proxyname="PBVRRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="PBVR Sampling">
            <Property name="SamplingMethod"/>
            <Property name="RepeatLevel"/>
            <Property name="ImageResolution"/>
            <Property name="SampleForView"/>
            <Property name="ViewMargin"/>
            <Property name="ResampleFactor"/>
            <Property name="ParticleBudget"/>
            <Property name="Delta"/>
            <Property name="PregeneratedParticles"/>
            <Property name="Seed"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Representation" value="PBVR"/>
            </Hints>
          </PropertyGroup>
          <PropertyGroup label="PBVR Drawing">
            <Property name="StillRepeatLevel"/>
            <Property name="InteractiveRepeatLevel"/>
            <Property name="Shading"/>
            <Property name="LambertAmbient"/>
            <Property name="LambertDiffuse"/>
            <Property name="RenderPath"/>
            <Property name="ParallelRendering"/>
            <Property name="GatherBudget"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Representation" value="PBVR"/>
            </Hints>
          </PropertyGroup>
          <Property name="NumberOfSamplings" panel_visibility="never"/>
          <Property name="SampledImageResolution" panel_visibility="never"/>
          <Property name="SampledRepeatLevel" panel_visibility="never"/>
          <Property name="LastRenderSeconds" panel_visibility="never"/>
          <Property name="LastParticleCount" panel_visibility="never"/>
          <Property name="LastUploadSeconds" panel_visibility="never"/>
          <Property name="LastRenderPath" panel_visibility="never"/>
          <Property name="LastParallelRendering" panel_visibility="never"/>
          <Property name="MostHeldParticles" panel_visibility="never"/>
          <Property name="TotalHeldParticles" panel_visibility="never"/>
          <Property name="LastParallelReason" panel_visibility="never"/>
          <Property name="ParticleCount" panel_visibility="never"/>
          <Property name="LastCompositeBytes" panel_visibility="never"/>
          <Property name="LastSamplingSeconds" panel_visibility="never"/>
          <Property name="ParticlePixels" panel_visibility="never"/>
          <Property name="LastSamplingReason" panel_visibility="never"/>
          <Property name="SampledCellFraction" panel_visibility="never"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
