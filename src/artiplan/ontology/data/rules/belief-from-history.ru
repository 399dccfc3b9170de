# The belief from the whole history at once (when a knowledge base is opened): each link
# at its bin in the latest accepted perception that saw it, into the belief's graph
# (scene:belief). rules/belief.ru keeps the same belief up to date one perception at a
# time. Each perception is read from its own named graph.
PREFIX ap: <http://artiplan.org/ontology#>
PREFIX scene: <http://artiplan.org/scene#>
INSERT { GRAPH scene:belief { ?link ap:believedBin ?bin ; ap:believedFrom ?p . } }
WHERE {
    {
        SELECT ?link (MAX(?seq) AS ?last) WHERE {
            GRAPH ?q { ?q a ap:AcceptedPerception ; ap:sequence ?seq ; ap:orientation ?o .
                       ?o ap:ofLink ?link ; ap:bin [] . }
        }
        GROUP BY ?link
    }
    GRAPH ?p { ?p a ap:AcceptedPerception ; ap:sequence ?last ; ap:orientation ?o .
               ?o ap:ofLink ?link ; ap:bin ?bin . }
}
