"""The structural model: parameters (:mod:`.params`, :mod:`.presets`, :mod:`.glossary`), the
blade models (:mod:`.blades`), the symbolic kinematics and derivation (:mod:`.kinematics`,
:mod:`.derive`), the generated code (:mod:`.codegen`), multiblade coordinates (:mod:`.mbc`) and
the assembled rotor-body system (:mod:`.system`)."""
