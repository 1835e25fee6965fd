<!-- Shared by every plugin scene here: a perspective camera, a floor, a ceiling light and the
     path integrator. Parameters: fov_axis, rfilter, spp, hide_emitters. -->
<scene version="3.0.0">
    <default name="fov_axis" value="x"/>
    <default name="rfilter" value="tent"/>
    <default name="spp" value="4"/>
    <default name="hide_emitters" value="false"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
        <integer name="rr_depth" value="3"/>
        <boolean name="hide_emitters" value="$hide_emitters"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="$fov_axis"/>
        <transform name="to_world">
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
</scene>
