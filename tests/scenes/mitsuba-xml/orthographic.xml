<!-- sensor orthographic: the image plane 2·2.2 wide (to_world scale), parallel rays.
     Parameters: rfilter, spp. -->
<scene version="3.0.0">
    <default name="rfilter" value="tent"/>
    <default name="spp" value="4"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
        <integer name="rr_depth" value="3"/>
    </integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale x="2.2" y="2.2"/>
            <lookat origin="0, 1.5, 5" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="$rfilter"/>
        </film>
    </sensor>
    <bsdf type="twosided" id="floor">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.55"/>
        </bsdf>
    </bsdf>
    <shape type="rectangle" id="Floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle" id="Back">
        <transform name="to_world">
            <scale value="3"/>
            <translate y="1.5" z="-3"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle" id="Light">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <scale x="0.5" y="0.5"/>
            <translate y="3"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="10, 9, 8"/>
        </emitter>
    </shape>
    <shape type="cube" id="Near">
        <transform name="to_world"><scale value="0.3"/><translate x="-0.9" y="0.3" z="2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.2, 0.2"/></bsdf>
    </shape>
    <shape type="cube" id="Middle">
        <transform name="to_world"><scale value="0.3"/><translate x="0" y="0.3" z="0.3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.8, 0.2"/></bsdf>
    </shape>
    <shape type="cube" id="Far">
        <transform name="to_world"><scale value="0.3"/><translate x="0.9" y="0.3" z="-2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.2, 0.8"/></bsdf>
    </shape>
</scene>
