<!-- A point light of intensity I = (2, 3, 4) W/sr at height 1 over a 100 × 100 diffuse plane of
     albedo 0.5, seen straight down by an orthographic camera with direct light only
     (max_depth 2): each point x of the plane sends L = ρ/π·I·cosθ/d² (d the distance to the
     light, θ the angle at x). tests/tests/delta_lights.rs compares pixel means with it. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="2"/>
    </integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale x="2" y="2"/>
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="12"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle" id="Plane">
        <transform name="to_world">
            <scale value="50"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5"/>
        </bsdf>
    </shape>
    <emitter type="point">
        <point name="position" x="0.3" y="-0.2" z="1"/>
        <rgb name="intensity" value="2, 3, 4"/>
    </emitter>
</scene>
