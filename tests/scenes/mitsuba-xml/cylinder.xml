<!-- shape cylinder: an upright tube by p0, p1 and radius, and a lying one by to_world. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="cylinder" id="Tube">
        <point name="p0" x="-0.6" y="0" z="0"/>
        <point name="p1" x="-0.6" y="1.2" z="0"/>
        <float name="radius" value="0.3"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.6, 0.4"/>
        </bsdf>
    </shape>
    <shape type="cylinder" id="Log">
        <transform name="to_world">
            <scale x="0.2" y="0.2" z="1.2"/>
            <rotate y="1" angle="70"/>
            <translate x="0.2" y="0.2" z="0.3"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.6, 0.5, 0.3"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
