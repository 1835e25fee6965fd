<!-- The environment furnace: a diffuse ball (reflectance $rho) inside an envmap of constant
     radiance $radiance (textures/white.exr, 8 x 5 texels of 1, times `scale`), the camera's
     view wholly inside the ball's silhouette. A convex ball sees only the map, so every pixel
     is rho * radiance, at any depth of 2 or more. -->
<scene version="3.0.0">
    <default name="rho" value="0.5"/>
    <default name="radiance" value="2"/>
    <integrator type="path">
        <integer name="max_depth" value="64"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="20"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="16"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="16"/>
            <integer name="height" value="16"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="textures/white.exr"/>
        <float name="scale" value="$radiance"/>
        <transform name="to_world">
            <rotate x="1" y="1" angle="35"/>
        </transform>
    </emitter>
    <shape type="sphere">
        <float name="radius" value="1"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="$rho"/>
        </bsdf>
    </shape>
</scene>
