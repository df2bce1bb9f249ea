<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="PBVRRepresentation" class="vtkPBVRRepresentation"
                         processes="client|renderserver|dataserver">
      <Documentation short_help="Particle-based volume rendering of the PBVR Layered Sampling filter's particles.">
        Renders the particles of the PBVR Layered Sampling filter with repeat-level ensemble averaging: each ensemble pass is drawn as opaque squares, depth-tested against the opaque geometry of the view, and the mean of the passes is shown.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>The particles.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Visibility of the particles.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RepeatLevel" label="Repeat Level" command="SetRepeatLevel"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="65535"/>
        <Documentation>Ensemble passes drawn in a still frame, at most the repeat level the particles were sampled with; 0 draws all of them.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InteractiveRepeatLevel" label="Interactive Repeat Level"
                         command="SetInteractiveRepeatLevel" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="65535"/>
        <Documentation>Ensemble passes drawn while the camera moves; 0 draws a sixteenth of them (at least one).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Shading" label="Shading" command="SetShading"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Lambert shading with the particles' normals (the filter's Compute Normals); without normals the colours are drawn unshaded.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LambertAmbient" label="Lambert Ambient" command="SetAmbient"
                            number_of_elements="1" default_values="0.3">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Ambient coefficient: colour * (ambient + diffuse * |N . L|), with a headlight L.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LambertDiffuse" label="Lambert Diffuse" command="SetDiffuse"
                            number_of_elements="1" default_values="0.7">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Diffuse coefficient of the Lambert shading.</Documentation>
      </DoubleVectorProperty>
    </RepresentationProxy>

    <Extension name="GeometryRepresentation">
      <RepresentationType subproxy="PBVRRepresentation" text="PBVR"/>
      <SubProxy>
        <Proxy name="PBVRRepresentation" proxygroup="representations" proxyname="PBVRRepresentation"/>
        <ExposedProperties>
          <PropertyGroup label="PBVR">
            <Property name="RepeatLevel"/>
            <Property name="InteractiveRepeatLevel"/>
            <Property name="Shading"/>
            <Property name="LambertAmbient"/>
            <Property name="LambertDiffuse"/>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="PBVRRepresentation" text="PBVR"/>
      <SubProxy>
        <Proxy name="PBVRRepresentation" proxygroup="representations" proxyname="PBVRRepresentation"/>
        <ExposedProperties>
          <PropertyGroup label="PBVR">
            <Property name="RepeatLevel"/>
            <Property name="InteractiveRepeatLevel"/>
            <Property name="Shading"/>
            <Property name="LambertAmbient"/>
            <Property name="LambertDiffuse"/>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
