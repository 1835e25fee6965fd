<!-- bsdf diffuse: rgb, spectrum (constant) and float reflectance, and the default 0.5. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="cube" id="Rgb">
        <transform name="to_world"><scale value="0.3"/><translate x="-1" y="0.3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2 0.5 0.8"/></bsdf>
    </shape>
    <shape type="cube" id="Spectrum">
        <transform name="to_world"><scale value="0.3"/><translate x="-0.3" y="0.3"/></transform>
        <bsdf type="diffuse"><spectrum name="reflectance" value="0.4"/></bsdf>
    </shape>
    <shape type="cube" id="Float">
        <transform name="to_world"><scale value="0.3"/><translate x="0.4" y="0.3"/></transform>
        <bsdf type="diffuse"><float name="reflectance" value="0.9"/></bsdf>
    </shape>
    <shape type="cube" id="Default">
        <transform name="to_world"><scale value="0.3"/><translate x="1.1" y="0.3"/></transform>
        <bsdf type="diffuse"/>
    </shape>
</scene>
