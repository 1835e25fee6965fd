<!-- integrator direct: common.xml's camera, floor and light with Mitsuba's direct integrator
     (emitters seen directly and one bounce, by MIS), over a rough metal ball and a cube. -->
<scene version="3.0.0">
    <default name="fov_axis" value="x"/>
    <default name="rfilter" value="tent"/>
    <default name="spp" value="4"/>
    <integrator type="direct"/>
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
    <shape type="sphere" id="Ball">
        <point name="center" x="-0.6" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.2"/>
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
    <shape type="cube" id="Box">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate y="1" angle="30"/>
            <translate x="0.7" y="0.35" z="0.2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.5, 0.7"/>
        </bsdf>
    </shape>
</scene>
