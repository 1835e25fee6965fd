<!-- shape shapegroup + instance: one group (a faceted tetrahedron and a cube, each
     with its own BSDF) placed three times: translated, rotated and scaled non-uniformly, and
     mirrored (`mirror_x`, -0.7; the tests' negative control sets it to 0.7). -->
<scene version="3.0.0">
    <default name="mirror_x" value="-0.7"/>
    <include filename="common.xml"/>
    <shape type="shapegroup" id="Group">
        <shape type="obj">
            <string name="filename" value="meshes/tetra.obj"/>
            <!-- Flat: Mitsuba's vertex normals are angle-weighted, which a non-uniform scale
                 does not commute with, Radiant's area-weighted (docs/mitsuba-import.md). -->
            <boolean name="face_normals" value="true"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.3, 0.2"/>
            </bsdf>
        </shape>
        <shape type="cube">
            <transform name="to_world">
                <scale value="0.2"/>
                <translate y="0.9"/>
            </transform>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.2, 0.4, 0.7"/>
            </bsdf>
        </shape>
    </shape>
    <shape type="instance">
        <ref id="Group"/>
        <transform name="to_world">
            <translate x="-1.1" y="0.5"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="Group"/>
        <transform name="to_world">
            <scale x="0.6" y="1.2" z="0.8"/>
            <rotate y="1" angle="35"/>
            <translate y="0.6"/>
        </transform>
    </shape>
    <shape type="instance">
        <ref id="Group"/>
        <transform name="to_world">
            <scale x="$mirror_x" y="0.7" z="0.7"/>
            <rotate z="1" angle="20"/>
            <translate x="1.1" y="0.45"/>
        </transform>
    </shape>
</scene>
