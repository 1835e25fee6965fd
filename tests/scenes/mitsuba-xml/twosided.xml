<!-- bsdf twosided around diffuse, by reference, seen from both sides of a tilted card. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <bsdf type="twosided" id="paper">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.9, 0.85, 0.8"/>
        </bsdf>
    </bsdf>
    <shape type="rectangle" id="Card">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate y="1" angle="70"/>
            <translate y="0.7"/>
        </transform>
        <ref name="bsdf" id="paper"/>
    </shape>
</scene>
